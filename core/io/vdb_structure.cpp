#include "core/io/vdb_structure.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include <openvdb/version.h>

#include "core/io/io_error.h"
#include "core/io/regular_file.h"

namespace bubblesim {
namespace {

// The file format versions whose layout the walk below knows (OpenVDB 6 to 10 write 224).
constexpr std::uint32_t kOldestWalkedVersion = 222;  // OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION
constexpr std::uint32_t kInstancingVersion = 216;    // descriptors name an instance parent
constexpr std::size_t kUuidChars = 36;

// Reads little-endian values with every read bounded by the file's size.
class BoundedReader {
 public:
  BoundedReader(const std::string& path) : in_(path, std::ios::binary) {
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    end_ = size_;
    in_.seekg(0);
  }
  bool opened() const { return static_cast<bool>(in_); }
  std::uint64_t size() const { return size_; }
  std::uint64_t position() const { return position_; }
  // Reads past `end` (at most the file's size) fail from now on: a part of the file that must
  // stay within its own bytes.
  void setEnd(std::uint64_t end) { end_ = end < size_ ? end : size_; }
  // The bytes left before the end.
  std::uint64_t left() const { return end_ > position_ ? end_ - position_ : 0; }

  template <class T>
  T value(const char* what) {
    T v{};
    bytes(reinterpret_cast<char*>(&v), sizeof(T), what);
    return v;
  }
  // A length-prefixed string (OpenVDB's Name): the length is checked before anything is read.
  std::string string(const char* what) {
    const std::uint32_t length = value<std::uint32_t>(what);
    require(length, what);
    std::string s(length, '\0');
    bytes(s.data(), length, what);
    return s;
  }
  void skip(std::uint64_t count, const char* what) {
    require(count, what);
    seek(position_ + count);
  }
  void seek(std::uint64_t to) {
    position_ = to;
    in_.seekg(static_cast<std::streamoff>(to));
  }
  // Throws unless `count` more bytes lie within the file.
  void require(std::uint64_t count, const char* what) const {
    if (count > left())
      fail(std::string(what) + " at byte " + std::to_string(position_) + " needs " +
           std::to_string(count) + " bytes, " + (end_ < size_ ? "its part" : "the file") + " has " +
           std::to_string(left()) + " left: truncated or damaged");
  }
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(why); }
  void read(char* to, std::uint64_t count, const char* what) { bytes(to, count, what); }

 private:
  void bytes(char* to, std::uint64_t count, const char* what) {
    require(count, what);
    in_.read(to, static_cast<std::streamsize>(count));
    if (!in_) fail(std::string("cannot read ") + what + " at byte " + std::to_string(position_));
    position_ += count;
  }

  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t end_ = 0;
  std::uint64_t position_ = 0;
};

// A string metadata value this long is not one bubblesim wrote.
constexpr std::uint32_t kLongestKeptValue = 256;

// A metadata map (the file's, or a grid's): a count, then per entry its name, type name and
// sized value. The string value named `wanted` (if any) goes to *found.
void walkMetadata(BoundedReader& r, const char* wanted = nullptr, std::string* found = nullptr) {
  const std::uint32_t count = r.value<std::uint32_t>("the metadata count");
  // Every entry takes at least three 4-byte lengths.
  if (count > r.left() / 12)
    r.fail("a metadata count of " + std::to_string(count) + " does not fit in the file");
  for (std::uint32_t m = 0; m < count; ++m) {
    const std::string name = r.string("a metadata name");
    const std::string type = r.string("a metadata type name");
    const std::uint32_t size = r.value<std::uint32_t>("a metadata value's size");
    if (wanted != nullptr && name == wanted && type == "string" && size <= kLongestKeptValue) {
      *found = std::string(size, '\0');  // read() checks the size against the bytes left
      r.read(found->data(), size, "a metadata value");
    } else {
      r.skip(size, "a metadata value");
    }
  }
}

// The start of a grid's own bytes, which must lie before its data blocks: the compression flags,
// the grid's metadata map and its transform's type name (OpenVDB reads every string by a length
// it trusts, up to 4 GiB). The topology and data blocks after them are OpenVDB's to read.
void walkGridHeader(BoundedReader& r, std::uint64_t grid_pos, std::uint64_t block_pos) {
  r.seek(grid_pos);
  r.setEnd(block_pos);
  r.value<std::uint32_t>("a grid's compression flags");
  walkMetadata(r);
  r.string("a grid's transform type");
  r.setEnd(r.size());
}

// The grid descriptors: name, type, instance parent and the grid's three offsets, which must be
// ordered and within the file; each grid's header is walked, then its end offset followed to
// the next descriptor.
void walkGrids(BoundedReader& r, std::uint32_t version) {
  const std::int32_t count = r.value<std::int32_t>("the grid count");
  if (count < 0 || static_cast<std::uint64_t>(count) > r.left() / 32)
    r.fail("a grid count of " + std::to_string(count) + " does not fit in the file");
  for (std::int32_t g = 0; g < count; ++g) {
    const std::string name = r.string("a grid name");
    r.string("a grid type name");
    if (version >= kInstancingVersion) r.string("a grid's instance parent");
    const auto grid_pos = r.value<std::int64_t>("a grid offset");
    const auto block_pos = r.value<std::int64_t>("a grid offset");
    const auto end_pos = r.value<std::int64_t>("a grid offset");
    const auto here = static_cast<std::int64_t>(r.position());
    if (!(grid_pos >= here && block_pos >= grid_pos && end_pos >= block_pos &&
          static_cast<std::uint64_t>(end_pos) <= r.size()))
      r.fail("grid \"" + name.substr(0, 64) + "\" claims bytes " + std::to_string(grid_pos) +
             " to " + std::to_string(end_pos) + " of a file of " + std::to_string(r.size()) +
             ": truncated or damaged");
    walkGridHeader(r, static_cast<std::uint64_t>(grid_pos), static_cast<std::uint64_t>(block_pos));
    r.seek(static_cast<std::uint64_t>(end_pos));
  }
}

// The header up to the file's metadata; false for a format whose layout the walk does not know.
bool walkHeader(BoundedReader& r, std::uint32_t& version, char& has_offsets) {
  if (r.size() == 0) r.fail("the file is empty");
  const auto magic = r.value<std::int64_t>("the header");
  if (magic != openvdb::OPENVDB_MAGIC) r.fail("no OpenVDB magic number at its start");
  version = r.value<std::uint32_t>("the header");
  if (version > openvdb::OPENVDB_FILE_VERSION)
    r.fail("file format " + std::to_string(version) + " is newer than this build reads (" +
           std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")");
  if (version < kOldestWalkedVersion) return false;  // laid out otherwise
  r.value<std::uint32_t>("the header");              // library major
  r.value<std::uint32_t>("the header");              // library minor
  has_offsets = r.value<char>("the header");
  r.skip(kUuidChars, "the header's UUID");
  return true;
}

void walk(BoundedReader& r) {
  std::uint32_t version = 0;
  char has_offsets = 0;
  if (!walkHeader(r, version, has_offsets)) return;  // OpenVDB checks the rest
  walkMetadata(r);
  if (has_offsets) walkGrids(r, version);
}

}  // namespace

bool startsWithVdbMagic(const std::string& path) {
  const std::string start = regularFileStart(path, sizeof(std::int64_t));
  std::int64_t magic = 0;
  if (start.size() != sizeof magic) return false;
  std::memcpy(&magic, start.data(), sizeof magic);
  return magic == openvdb::OPENVDB_MAGIC;
}

std::string vdbSceneHash(const std::string& path) {
  if (!startsWithVdbMagic(path)) return {};
  BoundedReader reader(path);
  std::string hash;
  try {
    std::uint32_t version = 0;
    char has_offsets = 0;
    if (reader.opened() && walkHeader(reader, version, has_offsets))
      walkMetadata(reader, "scene_hash", &hash);
  } catch (const std::runtime_error&) {
    return {};
  }
  return hash;
}

void checkVdbStructure(const std::string& path) {
  BoundedReader reader(path);
  try {
    if (!reader.opened()) reader.fail("cannot open it for reading");
    walk(reader);
  } catch (const std::runtime_error& e) {
    throw IoError(path + ": not a readable OpenVDB file (" + e.what() + ")");
  }
}

}  // namespace bubblesim
