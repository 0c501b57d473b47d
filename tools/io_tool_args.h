/**
 * \file io_tool_args.h
 * \brief Small argument helpers shared by the range-data tools (on top of pcl::console).
 */
#pragma once

#include <pcl/console/parse.h>

#include <set>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace tools {

/** \brief Splits argv into positional arguments; options must be known.
 * \param[in] switches options without a value (e.g. "-binary")
 * \param[in] value_options options followed by a value (e.g. "-every")
 * \param[out] positional the remaining arguments, in order
 * \param[out] error message when an unknown option or a missing value is found
 * \return false on error
 */
inline bool
splitArguments(int argc,
               char** argv,
               const std::set<std::string>& switches,
               const std::set<std::string>& value_options,
               std::vector<std::string>& positional,
               std::string& error)
{
  positional.clear();
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (value_options.count(arg)) {
      if (i + 1 >= argc) {
        error = "option " + arg + " needs a value";
        return false;
      }
      ++i;
    }
    else if (switches.count(arg))
      continue;
    else if (arg.size() > 1 && arg[0] == '-') {
      error = "unknown option '" + arg + "' (use -h for the list)";
      return false;
    }
    else
      positional.push_back(arg);
  }
  return true;
}

/** \brief Reads option \a name with pcl::console::parse_argument if it is present.
 * \return false (and sets \a error) if the option is present but its value does not parse
 */
template <typename T>
bool
optionValue(int argc, char** argv, const char* name, T& value, std::string& error)
{
  const int index = pcl::console::find_argument(argc, argv, name);
  if (index < 0)
    return true;
  T parsed = value;
  if (pcl::console::parse_argument(argc, argv, name, parsed) < 0 || index + 1 >= argc) {
    error = std::string("option ") + name + " has an invalid value '" +
            (index + 1 < argc ? argv[index + 1] : "") + "'";
    return false;
  }
  value = parsed;
  return true;
}

} // namespace tools
} // namespace pcl_simplex
