/**
 * \file errors.h
 * \brief Error policy of the core.
 *
 * | situation                                  | mechanism                                   |
 * |--------------------------------------------|---------------------------------------------|
 * | bad user input (empty data, alpha < 0, ...) | InvalidInputError (std::invalid_argument)   |
 * | API misuse: dead id, broken precondition    | PCL_SIMPLEX_CHECK -> TopologyError          |
 * | operation legitimately impossible           | canX() predicate; X() returns an invalid id |
 * | broken data structure                       | validate() report                           |
 * | numerical breakdown (NaN/Inf in a solver)   | NumericalError (std::runtime_error)         |
 *
 * No exception crosses the PCL adapter: it catches these and reports PCL_ERROR.
 */
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_simplex {

/** \brief Invalid input data or parameter; the message names the value and what was expected. */
class InvalidInputError : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

/** \brief Throw InvalidInputError("<what>: data point is not finite") unless every point is finite
  *  (points: a range of Vec3, checked with isFinite). */
template <typename Points>
void
requireFinitePoints(const Points& points, const std::string& what)
{
  for (const auto& p : points)
    if (!isFinite(p))
      throw InvalidInputError(what + ": data point is not finite");
}

/** \brief Misuse of a topology API (dead element, violated precondition). */
class TopologyError : public std::logic_error
{
public:
  using std::logic_error::logic_error;
};

/** \brief A solver produced a non-finite value. */
class NumericalError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] void throwTopologyError(const char* file, int line, const std::string& message);

/** \brief Throw InvalidInputError naming the parameter unless value is finite and in [lo, hi]
  * ((lo, hi] when lo_open). */
inline void
requireInRange(double value, double lo, double hi, bool lo_open, const char* name)
{
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok)
    throw InvalidInputError(std::string(name) + " = " + std::to_string(value) + ", expected a value in " +
                            (lo_open ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
} // namespace detail

} // namespace pcl_simplex

/** \brief Always-on precondition check that throws pcl_simplex::TopologyError with file:line. */
#define PCL_SIMPLEX_CHECK(cond, msg)                                                     \
  do {                                                                                   \
    if (!(cond))                                                                         \
      ::pcl_simplex::detail::throwTopologyError(__FILE__, __LINE__, (msg));              \
  } while (0)
