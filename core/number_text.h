// Numbers as text for the outputs written at every step (trajectory.csv, the TUM files, mc's
// per-step CSVs): the bytes of printf's "%.Nf", "%.Ne" and "%.Ng" in the "C" locale, made by
// std::to_chars, which the standard defines as printf's conversion with the given precision
// and which is several times faster than snprintf (no locale, no format string, no
// multiple-precision arithmetic). A 10-minute run formats about 1.6 million numbers.
#pragma once

#include <charconv>
#include <cstdio>
#include <string>
#include <system_error>

namespace irslam {

// Appends `v` as printf("%.<precision><f|e|g>") would write it ("nan", "-nan", "inf" included).
inline void AppendNumberText(std::string& out, double v, std::chars_format format, int precision) {
  // Holds every double in %e and %g, and in %f up to 30 decimals (DBL_MAX has 309 digits).
  char buf[352];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, format, precision);
  if (r.ec == std::errc()) {
    out.append(buf, r.ptr);
    return;
  }
  // A longer %f: printf itself, into a buffer of the length it asks for.
  const char* spec = format == std::chars_format::fixed        ? "%.*f"
                     : format == std::chars_format::scientific ? "%.*e"
                                                               : "%.*g";
  const int n = std::snprintf(nullptr, 0, spec, precision, v);
  std::string text(static_cast<std::size_t>(n > 0 ? n : 0), '\0');
  std::snprintf(text.data(), text.size() + 1, spec, precision, v);
  out += text;
}

inline void AppendFixed(std::string& out, double v, int precision) {
  AppendNumberText(out, v, std::chars_format::fixed, precision);
}
inline void AppendScientific(std::string& out, double v, int precision) {
  AppendNumberText(out, v, std::chars_format::scientific, precision);
}
inline void AppendGeneral(std::string& out, double v, int precision) {
  AppendNumberText(out, v, std::chars_format::general, precision);
}

}  // namespace irslam
