/**
 * \file io_errors.h
 * \brief Exceptions of the range-data input layer (pcl_simplex::io).
 *
 * Every message names the offending value and what was expected, e.g.
 * "Cyberware echo 'scan': NLT=0 out of range (expected 1..32767)".
 * The tools catch them and print them with pcl::console::print_error.
 */
#pragma once

#include <stdexcept>

namespace pcl_simplex {
namespace io {

/** \brief Malformed, truncated or unsupported file content. */
class FormatError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** \brief A file cannot be opened, read, written or renamed. */
class FileError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** \brief Invalid parameter passed to a reader, writer or merge step. */
class ParameterError : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

} // namespace io
} // namespace pcl_simplex
