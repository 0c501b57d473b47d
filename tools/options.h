/** \file options.h
 *  \brief One option table per tool: it generates the help, splits and checks argv (unknown
 *         options, missing values, repeated options, the number of file arguments) and parses
 *         every number strictly (the whole word; integers as integers; the range checked before
 *         the value is converted). PCL-free, so the core-only tools use it too.
 *
 * \code
 * int vertices = 500;
 * double alpha = 0.3;
 * bool quiet = false;
 * pcl_simplex::tools::OptionTable table("input.pcd output.ply", "Fits a mesh.");
 * table.integer("-vertices", vertices, Range::closed(20, 5000000), "N", "vertices of the sphere")
 *      .real("-alpha", alpha, Range::openLow(0, 1), "A", "internal-force gain")
 *      .flag("-quiet", quiet, "no progress bar")
 *      .positionals(2, 2);
 * std::vector<std::string> files;
 * std::string error;
 * switch (table.parse(argc, argv, files, error)) { ... }
 * \endcode
 *
 * The look is pcl_tools': `-option value`, `-h` (or `--help`) prints the help. The value of an
 * option with a value is always the next word, even when it starts with '-' ("-sor -3" is an
 * out-of-range value, not an unknown option).
 */
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace tools {

/** \brief The values a numeric option accepts: [min, max], either end open, optionally 0 as well
 *  (an "off" value outside the interval, e.g. 0 or (1, 1e6]). */
struct Range
{
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  bool zero_off = false; ///< 0 is accepted too and means zero_means
  const char* zero_means = "off"; ///< what 0 stands for in the help and the errors

  /** \brief [lo, hi] */
  static Range closed(double lo, double hi);
  /** \brief (lo, hi] */
  static Range openLow(double lo, double hi);
  /** \brief [lo, hi) */
  static Range openHigh(double lo, double hi);
  /** \brief [lo, +inf) */
  static Range atLeast(double lo);
  /** \brief (lo, +inf) */
  static Range above(double lo);
  /** \brief This range, and 0 meaning "off" (or what `means` says, e.g. "from the data"). */
  Range orZero(const char* means = "off") const;

  bool contains(double value) const;
  /** \brief "[0.1, 1]", "(0, 1]", ">= 1", "20 to 5000000" (integer), "0 (off) or (1, 1e+06]". */
  std::string text(bool integer) const;
};

/** \brief Options of one tool, with their targets, ranges and help. */
class OptionTable
{
public:
  enum class Status
  {
    Ok,   ///< parsed; targets hold the given values (others keep their defaults)
    Help, ///< -h or --help was given: print help() and exit 0
    Error ///< bad arguments: print the error and exit 1
  };

  /** \param[in] usage what follows the program name in the syntax line, e.g. "input.pcd output.ply"
   *  \param[in] description a paragraph printed under the syntax line (may be empty) */
  explicit OptionTable(std::string usage, std::string description = "");

  /** \brief An integer option ("2.7", "1e3" and overflow are refused); the default shown in the
   *  help is target's value now. */
  OptionTable& integer(const std::string& name, int& target, Range range, const std::string& value_name,
                       const std::string& help);
  OptionTable& integer(const std::string& name, long long& target, Range range, const std::string& value_name,
                       const std::string& help);
  /** \brief A finite real option ("inf", "nan", "1e400" are refused). */
  OptionTable& real(const std::string& name, double& target, Range range, const std::string& value_name,
                    const std::string& help);
  /** \brief count comma-separated integers (count 0: one or more), each in range. */
  OptionTable& integers(const std::string& name, std::vector<int>& target, std::size_t count, Range range,
                        const std::string& value_name, const std::string& help);
  /** \brief count comma-separated finite reals (count 0: one or more), each in range. */
  OptionTable& reals(const std::string& name, std::vector<double>& target, std::size_t count, Range range,
                     const std::string& value_name, const std::string& help);
  /** \brief A text option (a file name, a list parsed by the tool, ...). */
  OptionTable& text(const std::string& name, std::string& target, const std::string& value_name,
                    const std::string& help);
  /** \brief A text option that may be given several times; every value is appended. */
  OptionTable& texts(const std::string& name, std::vector<std::string>& target, const std::string& value_name,
                     const std::string& help);
  /** \brief A switch: target becomes true when given. */
  OptionTable& flag(const std::string& name, bool& target, const std::string& help);
  /** \brief Replace the default shown in the help for the option added last (e.g. "sphere"). */
  OptionTable& defaultText(const std::string& text);
  /** \brief Accepted number of file (positional) arguments; default 0 to 0. */
  OptionTable& positionals(std::size_t min, std::size_t max);
  /** \brief A paragraph printed after the option list (exit codes, notes). */
  OptionTable& note(const std::string& text);

  /** \brief Parse argv[1..argc-1]: file arguments go to positional, option values to their targets.
   *  A -h / --help anywhere gives Status::Help before anything else is checked. On Status::Error,
   *  error says what is wrong (naming the option and the value) and targets may be partly set. */
  Status parse(int argc, const char* const* argv, std::vector<std::string>& positional, std::string& error);
  Status parse(int argc, char** argv, std::vector<std::string>& positional, std::string& error)
  {
    return parse(argc, const_cast<const char* const*>(argv), positional, error);
  }

  /** \brief Whether the last parse() saw option name. */
  bool given(const std::string& name) const;

  /** \brief The help: syntax line, description, every option with its value, meaning, range and
   *  default, -h, then the notes. */
  std::string help(const std::string& program) const;

private:
  enum class Kind
  {
    Int,
    LongLong,
    Real,
    Ints,
    Reals,
    Text,
    Texts,
    Flag
  };
  struct Entry
  {
    std::string name;
    Kind kind;
    void* target;
    Range range;
    std::size_t count; // for Ints / Reals
    std::string value_name;
    std::string help;
    std::string default_text;
    bool given;
  };
  OptionTable& add(Entry entry);
  Entry* find(const std::string& name);
  bool assign(Entry& entry, const std::string& value, std::string& error);

  std::string usage_;
  std::string description_;
  std::vector<Entry> entries_;
  std::vector<std::string> notes_;
  std::size_t min_positionals_ = 0;
  std::size_t max_positionals_ = 0;
};

/** \brief count comma-separated finite reals of option's word, strictly parsed; false with error
 *  naming the option and word. For lists a tool parses itself (a -part box given several times). */
bool parseRealList(const std::string& option, const std::string& word, std::size_t count, std::vector<double>& values,
                   std::string& error);

/** \brief The whitespace-separated non-negative integers of text (an index list file's contents);
 *  false with error naming what (e.g. the file) and the first bad word. */
bool parseIndexList(const std::string& what, const std::string& text, std::vector<long long>& values,
                    std::string& error);

} // namespace tools
} // namespace pcl_simplex
