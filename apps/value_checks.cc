#include "apps/value_checks.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace irslam::app {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// True when `text` is [+-]? (d+ (. d*)? | . d+) ([eE] [+-]? d+)?.
bool IsDecimalNumberText(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && IsDigit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < text.size() && IsDigit(text[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == text.size();
}

// The text as the message quotes it: cut to a readable length.
std::string Shown(std::string_view text) {
  if (text.size() > 40) return "\"" + std::string(text.substr(0, 37)) + "...\"";
  return "\"" + std::string(text) + "\"";
}

std::string IntegerRangeText(const IntegerBounds& b) {
  return "[" + std::to_string(b.lo) + ", " + std::to_string(b.hi) + "]";
}

}  // namespace

std::string HumanNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string RangeText(const Bounds& b) {
  return std::string(b.lo_open ? "(" : "[") + HumanNumber(b.lo) + ", " + HumanNumber(b.hi) + "]";
}

std::optional<std::string> CheckNumber(double v, const Bounds& b) {
  const bool inside = std::isfinite(v) && (b.lo_open ? v > b.lo : v >= b.lo) && v <= b.hi;
  if (inside) return std::nullopt;
  return "expected " + std::string(b.what) + " in " + RangeText(b) + ", got " + HumanNumber(v);
}

std::optional<std::string> CheckInteger(std::int64_t v, const IntegerBounds& b) {
  if (v >= b.lo && v <= b.hi) return std::nullopt;
  return "expected " + std::string(b.what) + " in " + IntegerRangeText(b) + ", got " +
         std::to_string(v);
}

std::optional<double> ParseDecimalNumber(std::string_view text) {
  if (!IsDecimalNumberText(text)) return std::nullopt;
  // from_chars reads exactly this grammar (without a leading '+') and ignores the locale.
  if (text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: tell them apart by the exponent's sign.
    const std::size_t e = text.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < text.size() && text[e + 1] == '-';
    const bool negative = text.front() == '-';
    if (tiny) return negative ? -0.0 : 0.0;
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> ParseDecimalUnsigned(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  for (char c : text) {
    if (!IsDigit(c)) return std::nullopt;
  }
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<std::int64_t> ParseDecimalInteger(std::string_view text) {
  const bool negative = !text.empty() && text.front() == '-';
  if (negative) text.remove_prefix(1);
  const std::optional<std::uint64_t> magnitude = ParseDecimalUnsigned(text);
  if (!magnitude) return std::nullopt;
  constexpr std::uint64_t kMax = std::numeric_limits<std::int64_t>::max();
  if (negative) {
    if (*magnitude > kMax + 1) return std::nullopt;
    return *magnitude == kMax + 1 ? std::numeric_limits<std::int64_t>::min()
                                  : -static_cast<std::int64_t>(*magnitude);
  }
  if (*magnitude > kMax) return std::nullopt;
  return static_cast<std::int64_t>(*magnitude);
}

CLI::Validator NumberIn(const Bounds& bounds) {
  const Bounds b = bounds;
  return CLI::Validator(
      [b](std::string& text) -> std::string {
        const std::optional<double> v = ParseDecimalNumber(text);
        if (!v) {
          return "expected " + std::string(b.what) + " in " + RangeText(b) +
                 " as a decimal number, got " + Shown(text);
        }
        if (const auto error = CheckNumber(*v, b)) return *error;
        return "";  // decimal text: CLI11's own conversion reads it as written
      },
      "in " + RangeText(b));
}

CLI::Validator IntegerIn(const IntegerBounds& bounds) {
  const IntegerBounds b = bounds;
  return CLI::Validator(
      [b](std::string& text) -> std::string {
        const std::optional<std::int64_t> v = ParseDecimalInteger(text);
        if (!v) {
          return "expected " + std::string(b.what) + " in " + IntegerRangeText(b) +
                 " as a decimal integer, got " + Shown(text);
        }
        if (const auto error = CheckInteger(*v, b)) return *error;
        text = std::to_string(*v);
        return "";
      },
      "integer in " + IntegerRangeText(b));
}

CLI::Validator SeedNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<std::uint64_t> v = ParseDecimalUnsigned(text);
        if (!v) {
          return "expected a seed: a decimal integer in [0, 18446744073709551615], got " +
                 Shown(text);
        }
        text = std::to_string(*v);
        return "";
      },
      "integer in [0, 2^64 - 1]");
}

}  // namespace irslam::app
