#include "options.h"

// The strict whole-word number parsing of the range-data readers (src/io), shared with them.
#include "number_parsing.h"

#include <cctype>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace pcl_simplex {
namespace tools {

namespace {

std::string
formatNumber(double v)
{
  char buf[64];
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  else
    std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

/** An optional sign and digits only: an integer too large for 64 bits, not a malformed one. */
bool
integerSyntax(const std::string& text)
{
  std::size_t i = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  if (i == text.size())
    return false;
  for (; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9')
      return false;
  return true;
}

std::vector<std::string>
splitCommas(const std::string& text)
{
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    items.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos)
      return items;
    start = comma + 1;
  }
}

/** "an integer 1 to 64", "a number in (0, 1]", "0 (off) or a number in (1, 1000000]". */
std::string
expectedValue(Range range, bool integer)
{
  const bool zero_off = range.zero_off;
  range.zero_off = false;
  std::string phrase;
  if (!std::isfinite(range.min) && !std::isfinite(range.max))
    phrase = integer ? "an integer" : "a finite number";
  else {
    const std::string bounds = range.text(integer);
    phrase = std::string(integer ? "an integer " : "a number ") +
             (bounds[0] == '[' || bounds[0] == '(' ? "in " : "") + bounds;
  }
  return zero_off ? "0 (" + std::string(range.zero_means) + ") or " + phrase : phrase;
}

/** Parse one number of an option; integer: whole-word integer. error names the option and word. */
bool
parseNumber(const std::string& option, const std::string& word, bool integer, bool int_sized, const Range& range,
            double& value, long long& integer_value, std::string& error)
{
  const std::string expected = " (expected " + expectedValue(range, integer) + ")";
  if (integer) {
    std::int64_t v = 0;
    if (!io::detail::parseInteger(word, v)) {
      error = option + " " + word + ": " + (integerSyntax(word) ? "out of range" : "not an integer") + expected;
      return false;
    }
    integer_value = static_cast<long long>(v);
    value = static_cast<double>(v);
  }
  else if (!io::detail::parseReal(word, value)) {
    error = option + " " + word + ": not a finite number" + expected;
    return false;
  }
  const bool fits = !int_sized || (integer_value >= INT_MIN && integer_value <= INT_MAX);
  if (!fits || !range.contains(value)) {
    error = option + " " + word + ": out of range" + expected;
    return false;
  }
  return true;
}

std::string
joinNumbers(const std::vector<double>& values)
{
  std::string s;
  for (std::size_t i = 0; i < values.size(); ++i)
    s += (i ? "," : "") + formatNumber(values[i]);
  return s;
}

} // namespace

Range
Range::closed(double lo, double hi)
{
  Range r;
  r.min = lo;
  r.max = hi;
  return r;
}

Range
Range::openLow(double lo, double hi)
{
  Range r = closed(lo, hi);
  r.min_open = true;
  return r;
}

Range
Range::openHigh(double lo, double hi)
{
  Range r = closed(lo, hi);
  r.max_open = true;
  return r;
}

Range
Range::atLeast(double lo)
{
  Range r;
  r.min = lo;
  return r;
}

Range
Range::above(double lo)
{
  Range r = atLeast(lo);
  r.min_open = true;
  return r;
}

Range
Range::orZero(const char* means) const
{
  Range r = *this;
  r.zero_off = true;
  r.zero_means = means;
  return r;
}

bool
Range::contains(double value) const
{
  if (!std::isfinite(value))
    return false;
  if (zero_off && value == 0.0)
    return true;
  const bool above_min = min_open ? value > min : value >= min;
  const bool below_max = max_open ? value < max : value <= max;
  return above_min && below_max;
}

std::string
Range::text(bool integer) const
{
  std::string t;
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (integer) {
    const double lo = min_open ? std::floor(min) + 1 : std::ceil(min);
    const double hi = max_open ? std::ceil(max) - 1 : std::floor(max);
    if (has_min && has_max)
      t = formatNumber(lo) + " to " + formatNumber(hi);
    else if (has_min)
      t = ">= " + formatNumber(lo);
    else if (has_max)
      t = "<= " + formatNumber(hi);
    else
      t = "any";
  }
  else if (has_min && has_max)
    t = (min_open ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) + (max_open ? ")" : "]");
  else if (has_min)
    t = (min_open ? "> " : ">= ") + formatNumber(min);
  else if (has_max)
    t = (max_open ? "< " : "<= ") + formatNumber(max);
  else
    t = "any finite value";
  return zero_off ? "0 (" + std::string(zero_means) + ") or " + t : t;
}

OptionTable::OptionTable(std::string usage, std::string description)
  : usage_(std::move(usage)), description_(std::move(description))
{}

OptionTable&
OptionTable::add(Entry entry)
{
  entry.given = false;
  entries_.push_back(std::move(entry));
  return *this;
}

OptionTable&
OptionTable::integer(const std::string& name, int& target, Range range, const std::string& value_name,
                     const std::string& help)
{
  return add({name, Kind::Int, &target, range, 1, value_name, help, std::to_string(target), false});
}

OptionTable&
OptionTable::integer(const std::string& name, long long& target, Range range, const std::string& value_name,
                     const std::string& help)
{
  return add({name, Kind::LongLong, &target, range, 1, value_name, help, std::to_string(target), false});
}

OptionTable&
OptionTable::real(const std::string& name, double& target, Range range, const std::string& value_name,
                  const std::string& help)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", target);
  return add({name, Kind::Real, &target, range, 1, value_name, help, buf, false});
}

OptionTable&
OptionTable::integers(const std::string& name, std::vector<int>& target, std::size_t count, Range range,
                      const std::string& value_name, const std::string& help)
{
  return add({name, Kind::Ints, &target, range, count, value_name, help,
              joinNumbers(std::vector<double>(target.begin(), target.end())), false});
}

OptionTable&
OptionTable::reals(const std::string& name, std::vector<double>& target, std::size_t count, Range range,
                   const std::string& value_name, const std::string& help)
{
  return add({name, Kind::Reals, &target, range, count, value_name, help, joinNumbers(target), false});
}

OptionTable&
OptionTable::text(const std::string& name, std::string& target, const std::string& value_name,
                  const std::string& help)
{
  return add({name, Kind::Text, &target, Range(), 1, value_name, help, target.empty() ? "none" : target, false});
}

OptionTable&
OptionTable::texts(const std::string& name, std::vector<std::string>& target, const std::string& value_name,
                   const std::string& help)
{
  return add({name, Kind::Texts, &target, Range(), 1, value_name, help, "none", false});
}

OptionTable&
OptionTable::flag(const std::string& name, bool& target, const std::string& help)
{
  return add({name, Kind::Flag, &target, Range(), 0, "", help, target ? "on" : "off", false});
}

OptionTable&
OptionTable::defaultText(const std::string& text)
{
  if (!entries_.empty())
    entries_.back().default_text = text;
  return *this;
}

OptionTable&
OptionTable::positionals(std::size_t min, std::size_t max)
{
  min_positionals_ = min;
  max_positionals_ = std::max(min, max);
  return *this;
}

OptionTable&
OptionTable::note(const std::string& text)
{
  notes_.push_back(text);
  return *this;
}

OptionTable::Entry*
OptionTable::find(const std::string& name)
{
  for (Entry& e : entries_)
    if (e.name == name)
      return &e;
  return nullptr;
}

bool
OptionTable::given(const std::string& name) const
{
  for (const Entry& e : entries_)
    if (e.name == name)
      return e.given;
  return false;
}

bool
OptionTable::assign(Entry& e, const std::string& value, std::string& error)
{
  double real = 0.0;
  long long whole = 0;
  switch (e.kind) {
  case Kind::Int:
  case Kind::LongLong:
    if (!parseNumber(e.name, value, true, e.kind == Kind::Int, e.range, real, whole, error))
      return false;
    if (e.kind == Kind::Int)
      *static_cast<int*>(e.target) = static_cast<int>(whole);
    else
      *static_cast<long long*>(e.target) = whole;
    return true;
  case Kind::Real:
    if (!parseNumber(e.name, value, false, false, e.range, real, whole, error))
      return false;
    *static_cast<double*>(e.target) = real;
    return true;
  case Kind::Ints:
  case Kind::Reals: {
    const bool integer = e.kind == Kind::Ints;
    const std::vector<std::string> items = splitCommas(value);
    if (e.count > 0 && items.size() != e.count) {
      error = e.name + " " + value + ": expected " + std::to_string(e.count) + " comma-separated " +
              (integer ? "integers" : "numbers") + " (" + e.value_name + "), got " + std::to_string(items.size());
      return false;
    }
    std::vector<double> reals;
    std::vector<int> ints;
    for (const std::string& item : items) {
      if (!parseNumber(e.name, item, integer, integer, e.range, real, whole, error)) {
        if (items.size() > 1)
          error += " in '" + value + "'";
        return false;
      }
      reals.push_back(real);
      ints.push_back(static_cast<int>(whole));
    }
    if (integer)
      *static_cast<std::vector<int>*>(e.target) = ints;
    else
      *static_cast<std::vector<double>*>(e.target) = reals;
    return true;
  }
  case Kind::Text:
  case Kind::Texts:
    if (value.empty()) {
      error = e.name + " needs a non-empty " + e.value_name;
      return false;
    }
    if (e.kind == Kind::Text)
      *static_cast<std::string*>(e.target) = value;
    else
      static_cast<std::vector<std::string>*>(e.target)->push_back(value);
    return true;
  case Kind::Flag:
    *static_cast<bool*>(e.target) = true;
    return true;
  }
  return false;
}

OptionTable::Status
OptionTable::parse(int argc, const char* const* argv, std::vector<std::string>& positional, std::string& error)
{
  positional.clear();
  error.clear();
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help")
      return Status::Help;
  for (Entry& e : entries_)
    e.given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    Entry* e = find(arg);
    if (e == nullptr) {
      if (arg.size() > 1 && arg[0] == '-') {
        error = "unknown option '" + arg + "'";
        const std::string alternative = arg.compare(0, 2, "--") == 0 ? arg.substr(1) : "-" + arg;
        if (find(alternative) != nullptr)
          error += " (did you mean " + alternative + "?)";
        error += "; -h lists the options";
        return Status::Error;
      }
      positional.push_back(arg);
      continue;
    }
    if (e->kind == Kind::Flag) {
      e->given = true;
      assign(*e, "", error);
      continue;
    }
    if (i + 1 >= argc) {
      error = "option " + e->name + " needs a value (" + e->value_name + ")";
      return Status::Error;
    }
    if (e->given && e->kind != Kind::Texts) {
      error = "option " + e->name + " is given twice";
      return Status::Error;
    }
    e->given = true;
    if (!assign(*e, argv[++i], error))
      return Status::Error;
  }
  if (positional.size() < min_positionals_ || positional.size() > max_positionals_) {
    std::string expected;
    if (max_positionals_ == 0)
      expected = "no file argument";
    else if (min_positionals_ == max_positionals_)
      expected = std::to_string(min_positionals_) + " file argument" + (min_positionals_ > 1 ? "s" : "");
    else if (max_positionals_ == static_cast<std::size_t>(-1))
      expected = "at least " + std::to_string(min_positionals_) + " file argument" + (min_positionals_ > 1 ? "s" : "");
    else
      expected = std::to_string(min_positionals_) + " to " + std::to_string(max_positionals_) + " file arguments";
    error = "expected " + expected + " (" + usage_ + "), got " + std::to_string(positional.size());
    for (std::size_t k = 0; k < positional.size(); ++k)
      error += (k ? " '" : ": '") + positional[k] + "'";
    error += "; see -h";
    return Status::Error;
  }
  return Status::Ok;
}

std::string
OptionTable::help(const std::string& program) const
{
  constexpr std::size_t kColumn = 24;
  const std::string indent(4 + kColumn + 3, ' ');
  std::string out = "Syntax is: " + program + (usage_.empty() ? "" : " " + usage_) +
                    (entries_.empty() ? "" : " <options>") + "\n";
  if (!description_.empty())
    out += "  " + description_ + "\n";
  out += "  where options are:\n";
  auto line = [&](const std::string& head, std::string text) {
    std::string h = head;
    if (h.size() < kColumn)
      h.resize(kColumn, ' ');
    for (std::size_t p = text.find('\n'); p != std::string::npos; p = text.find('\n', p + 1 + indent.size()))
      text.insert(p + 1, indent);
    out += "    " + h + " : " + text + "\n";
  };
  for (const Entry& e : entries_) {
    std::string text = e.help + " (";
    const bool numeric = e.kind == Kind::Int || e.kind == Kind::LongLong || e.kind == Kind::Real ||
                         e.kind == Kind::Ints || e.kind == Kind::Reals;
    const bool integer = e.kind == Kind::Int || e.kind == Kind::LongLong || e.kind == Kind::Ints;
    if (numeric) {
      const bool bounded = std::isfinite(e.range.min) || std::isfinite(e.range.max) || e.range.zero_off;
      if (bounded)
        text += (e.kind == Kind::Ints || e.kind == Kind::Reals ? "each " : "") + e.range.text(integer) + "; ";
    }
    if (e.kind == Kind::Texts)
      text += "repeatable; ";
    text += "default: " + e.default_text + ")";
    line(e.name + (e.value_name.empty() ? "" : " " + e.value_name), text);
  }
  line("-h", "print this help and exit");
  for (const std::string& n : notes_)
    out += "  " + n + "\n";
  return out;
}

bool
parseRealList(const std::string& option, const std::string& word, std::size_t count, std::vector<double>& values,
              std::string& error)
{
  const std::vector<std::string> items = splitCommas(word);
  values.clear();
  if (items.size() != count) {
    error = option + " " + word + ": expected " + std::to_string(count) + " comma-separated numbers";
    return false;
  }
  for (const std::string& item : items) {
    double v = 0;
    long long unused = 0;
    if (!parseNumber(option, item, false, false, Range(), v, unused, error))
      return false;
    values.push_back(v);
  }
  return true;
}

bool
parseIndexList(const std::string& what, const std::string& text, std::vector<long long>& values, std::string& error)
{
  values.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])))
      ++i;
    const std::size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])))
      ++i;
    if (start == i)
      break;
    const std::string word = text.substr(start, i - start);
    std::int64_t v = 0;
    if (!io::detail::parseInteger(word, v) || v < 0) {
      error = what + ": '" + word + "' is not a point index (a non-negative integer)";
      return false;
    }
    values.push_back(static_cast<long long>(v));
  }
  return true;
}

} // namespace tools
} // namespace pcl_simplex
