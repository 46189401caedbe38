// \brief Why a write failed, in words a user acts on: a full disk (or quota) is named as such,
// with the space left on the file system, whatever the library that wrote reported
// (OpenVDB's File::write does not check its stream; the read-back then fails with "KeyError").
#pragma once

#include <string>

namespace bubblesim {

// "no space left on device (12.0 KiB free on the file system of <folder>)" when `error` is
// ENOSPC or EDQUOT, or when that file system has less than 1 MiB free; "" otherwise. `path` is
// the file that was being written; call it before the failed file is removed.
std::string diskFullReason(const std::string& path, int error);

// diskFullReason, else strerror(error) ("" for error 0).
std::string writeFailureReason(const std::string& path, int error);

}  // namespace bubblesim
