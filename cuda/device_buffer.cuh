// \brief Device buffers for the CUDA backend's workspaces (cuda/advection.cu,
// cuda/viscosity_cg.cu): one cudaMalloc per buffer, kept while its size is unchanged, free
// device memory checked before anything is allocated, every CUDA call checked. Internal to the
// .cu files.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace bubblesim::cuda {
namespace {

// Throws std::runtime_error "<owner>: <what> failed: <CUDA's reason>" unless status is success.
void checkCuda(cudaError_t status, const char* owner, const char* what) {
  if (status != cudaSuccess)
    throw std::runtime_error(std::string(owner) + ": " + what +
                             " failed: " + cudaGetErrorString(status));
}

class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  ~DeviceBuffer() {
    if (data_) cudaFree(data_);  // may run at process teardown: errors ignored
  }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;

  std::size_t bytes() const { return bytes_; }
  template <class T>
  T* as() const {
    return static_cast<T*>(data_);
  }
  void release() {
    if (data_) checkCuda(cudaFree(data_), "CUDA", "cudaFree");
    data_ = nullptr;
    bytes_ = 0;
  }
  void allocate(std::size_t bytes) {
    release();
    if (bytes == 0) return;
    checkCuda(cudaMalloc(&data_, bytes), "CUDA", "cudaMalloc");
    bytes_ = bytes;
  }

 private:
  void* data_ = nullptr;
  std::size_t bytes_ = 0;
};

struct SizeRequest {
  DeviceBuffer* buffer;
  std::size_t bytes;
};

// Gives every buffer exactly the requested size, keeping those that already have it; checks
// free device memory before allocating anything ("<owner> needs N bytes of device memory, M
// available").
void reserve(const char* owner, std::initializer_list<SizeRequest> requests) {
  std::size_t needed = 0;
  for (const SizeRequest& r : requests)
    if (r.buffer->bytes() != r.bytes) {
      r.buffer->release();
      needed += r.bytes;
    }
  if (needed == 0) return;
  std::size_t free_bytes = 0, total_bytes = 0;
  checkCuda(cudaMemGetInfo(&free_bytes, &total_bytes), owner, "cudaMemGetInfo");
  if (needed > free_bytes)
    throw std::runtime_error(std::string(owner) + " needs " + std::to_string(needed) +
                             " bytes of device memory, " + std::to_string(free_bytes) +
                             " available");
  for (const SizeRequest& r : requests)
    if (r.buffer->bytes() != r.bytes) r.buffer->allocate(r.bytes);
}

void upload(const DeviceBuffer& to, const void* from, std::size_t bytes) {
  checkCuda(cudaMemcpy(to.as<void>(), from, bytes, cudaMemcpyHostToDevice), "CUDA",
            "cudaMemcpy (host to device)");
}

void download(void* to, const DeviceBuffer& from, std::size_t bytes) {
  checkCuda(cudaMemcpy(to, from.as<void>(), bytes, cudaMemcpyDeviceToHost), "CUDA",
            "cudaMemcpy (device to host)");
}

}  // namespace
}  // namespace bubblesim::cuda
