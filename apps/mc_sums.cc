#include "apps/mc_sums.h"

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/angle.h"
#include "slam/trajectory_evaluation.h"

namespace irslam::app {
namespace {

constexpr const char* kSeriesHeader =
    "step,time_s,runs,nees_valid,saturated,nees_pose,nees_position,nees_heading,"
    "err2_x,err2_y,err2_theta,var_x,var_y,var_theta";
constexpr const char* kErrorHeader =
    "step,err_x_m,err_y_m,err_theta_rad,sigma_x_m,sigma_y_m,sigma_theta_rad";

std::vector<std::string_view> SplitCommas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::optional<std::int64_t> ParseCount(std::string_view text) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < 0) return std::nullopt;
  return v;
}

// Reads `text` line by line: checks the header, hands each data line's fields to `row`.
template <typename Row>
void ReadCsv(const std::string& text, const char* header, std::size_t fields,
             const std::string& where, Row row) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != header) {
    throw std::runtime_error(where + ": line 1: expected the header \"" + std::string(header) + "\"");
  }
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string_view> f = SplitCommas(line);
    const std::string at = where + ": line " + std::to_string(number);
    if (f.size() != fields) {
      throw std::runtime_error(at + ": expected " + std::to_string(fields) + " fields, got " +
                               std::to_string(f.size()));
    }
    row(f, at);
  }
}

}  // namespace

bool ExactSum::Add(double v) {
  if (!(v >= 0.0 && v < kMaxTerm)) return false;
  const double whole = std::floor(v);
  // v − ⌊v⌋ is exact; scaling by 2⁶⁴ is exact; only bits below 2⁻⁶⁴ are rounded away.
  const double scaled = std::nearbyint(std::ldexp(v - whole, 64));
  const auto frac = static_cast<std::uint64_t>(scaled);
  frac_ += frac;
  const std::uint64_t carry = frac_ < frac ? 1 : 0;
  int_ += static_cast<std::uint64_t>(whole) + carry;
  return true;
}

void ExactSum::Add(const ExactSum& other) {
  frac_ += other.frac_;
  const std::uint64_t carry = frac_ < other.frac_ ? 1 : 0;
  int_ += other.int_ + carry;
}

double ExactSum::value() const {
  return static_cast<double>(int_) + std::ldexp(static_cast<double>(frac_), -64);
}

std::string ExactSum::ToText() const {
  // printf's "%" PRIx64 ":%016" PRIx64, by std::to_chars (mc formats 9 sums a step).
  char buf[48];
  char* p = std::to_chars(buf, buf + 20, int_, 16).ptr;
  *p++ = ':';
  char frac[16];
  const char* end = std::to_chars(frac, frac + sizeof frac, frac_, 16).ptr;
  const std::size_t digits = static_cast<std::size_t>(end - frac);
  std::memset(p, '0', 16 - digits);
  std::memcpy(p + 16 - digits, frac, digits);
  return std::string(buf, p + 16);
}

std::optional<ExactSum> ExactSum::FromText(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0 || text.size() - colon - 1 != 16) return std::nullopt;
  ExactSum s;
  const char* b = text.data();
  auto r1 = std::from_chars(b, b + colon, s.int_, 16);
  if (r1.ec != std::errc() || r1.ptr != b + colon) return std::nullopt;
  auto r2 = std::from_chars(b + colon + 1, b + text.size(), s.frac_, 16);
  if (r2.ec != std::errc() || r2.ptr != b + text.size()) return std::nullopt;
  return s;
}

RunErrorSeries ErrorSeries(std::uint64_t seed, const std::vector<StepRecord>& steps) {
  RunErrorSeries out;
  out.seed = seed;
  out.steps.reserve(steps.size());
  for (const StepRecord& s : steps) out.steps.push_back(ErrorStep(s));
  return out;
}

RunErrorSeries::Step ErrorStep(const StepRecord& s) {
  return {s.estimate.x - s.truth.x, s.estimate.y - s.truth.y,
          WrapAngle(s.estimate.theta_rad - s.truth.theta_rad),
          std::sqrt(std::max(0.0, s.estimate_cov[0])),
          std::sqrt(std::max(0.0, s.estimate_cov[3])),
          std::sqrt(std::max(0.0, s.estimate_cov[5]))};
}

void McSeries::AddRun(const std::vector<StepRecord>& steps) { AddSteps(0, steps); }

void McSeries::AddSteps(std::size_t first, const std::vector<StepRecord>& steps) {
  if (first > steps_.size()) {
    throw std::logic_error("McSeries::AddSteps: step " + std::to_string(first) + " before step " +
                           std::to_string(steps_.size()));
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::size_t k = first + i;
    const StepRecord& s = steps[i];
    if (k == steps_.size()) {
      steps_.emplace_back().time_s = s.time_s;
    } else if (steps_[k].time_s != s.time_s) {
      throw std::runtime_error("Monte Carlo runs disagree on the time of step " +
                               std::to_string(k) + ": " + ExactNumber(steps_[k].time_s) +
                               " s vs " + ExactNumber(s.time_s) + " s");
    }
    McStepSums& sum = steps_[k];
    ++sum.runs;
    bool saturated = false;
    const slam::PoseNees nees = slam::ComputePoseNees(s.truth, s.estimate, ToMatrix(s.estimate_cov));
    if (nees.valid) {
      ++sum.nees_valid;
      if (nees.pose < ExactSum::kMaxTerm && nees.position < ExactSum::kMaxTerm &&
          nees.heading < ExactSum::kMaxTerm) {
        sum.nees_pose.Add(nees.pose);
        sum.nees_position.Add(nees.position);
        sum.nees_heading.Add(nees.heading);
      } else {
        saturated = true;
      }
    }
    const double ex = s.estimate.x - s.truth.x, ey = s.estimate.y - s.truth.y;
    const double et = WrapAngle(s.estimate.theta_rad - s.truth.theta_rad);
    saturated |= !sum.err2_x.Add(ex * ex);
    saturated |= !sum.err2_y.Add(ey * ey);
    saturated |= !sum.err2_theta.Add(et * et);
    saturated |= !sum.var_x.Add(std::max(0.0, s.estimate_cov[0]));
    saturated |= !sum.var_y.Add(std::max(0.0, s.estimate_cov[3]));
    saturated |= !sum.var_theta.Add(std::max(0.0, s.estimate_cov[5]));
    if (saturated) ++sum.saturated;
  }
}

void McSeries::Add(const McSeries& other) {
  for (std::size_t k = 0; k < other.steps_.size(); ++k) {
    const McStepSums& o = other.steps_[k];
    if (k == steps_.size()) {
      steps_.emplace_back().time_s = o.time_s;
    } else if (steps_[k].time_s != o.time_s) {
      throw std::runtime_error("Monte Carlo shards disagree on the time of step " +
                               std::to_string(k) + ": " + ExactNumber(steps_[k].time_s) +
                               " s vs " + ExactNumber(o.time_s) + " s");
    }
    McStepSums& s = steps_[k];
    s.runs += o.runs;
    s.nees_valid += o.nees_valid;
    s.saturated += o.saturated;
    s.nees_pose.Add(o.nees_pose);
    s.nees_position.Add(o.nees_position);
    s.nees_heading.Add(o.nees_heading);
    s.err2_x.Add(o.err2_x);
    s.err2_y.Add(o.err2_y);
    s.err2_theta.Add(o.err2_theta);
    s.var_x.Add(o.var_x);
    s.var_y.Add(o.var_y);
    s.var_theta.Add(o.var_theta);
  }
}

int DegreesOfFreedom(NeesPart part) {
  switch (part) {
    case NeesPart::kPose: return 3;
    case NeesPart::kPosition: return 2;
    case NeesPart::kHeading: return 1;
  }
  return 0;
}

double AneesAt(const McStepSums& s, NeesPart part, std::int64_t runs) {
  if (runs <= 0 || s.runs != runs || s.nees_valid != runs) return std::nan("");
  if (s.saturated > 0) return std::numeric_limits<double>::infinity();
  const ExactSum& sum = part == NeesPart::kPose       ? s.nees_pose
                        : part == NeesPart::kPosition ? s.nees_position
                                                      : s.nees_heading;
  return sum.value() / static_cast<double>(runs);
}

AneesSummary SummariseAnees(const McSeries& series, NeesPart part, std::int64_t runs,
                            std::size_t skip_steps) {
  AneesSummary out;
  out.band = slam::AverageNeesBand(static_cast<int>(runs), DegreesOfFreedom(part));
  double sum = 0.0;
  std::int64_t inside = 0;
  for (std::size_t k = skip_steps; k < series.steps().size(); ++k) {
    const double a = AneesAt(series.steps()[k], part, runs);
    if (std::isnan(a)) {
      ++out.steps_undefined;
      continue;
    }
    ++out.steps;
    if (std::isinf(a)) {
      ++out.steps_saturated;
      continue;
    }
    sum += a;
    inside += out.band.Contains(a) ? 1 : 0;
  }
  const std::int64_t finite = out.steps - out.steps_saturated;
  if (finite > 0) out.mean = sum / static_cast<double>(finite);
  if (out.steps > 0) out.in_band_fraction = static_cast<double>(inside) / static_cast<double>(out.steps);
  return out;
}

std::string SeriesToCsv(const McSeries& series) {
  std::string text = std::string(kSeriesHeader) + "\n";
  for (std::size_t k = 0; k < series.steps().size(); ++k) {
    const McStepSums& s = series.steps()[k];
    text += std::to_string(k) + ',' + ExactNumber(s.time_s) + ',' + std::to_string(s.runs) + ',' +
            std::to_string(s.nees_valid) + ',' + std::to_string(s.saturated);
    for (const ExactSum* v : {&s.nees_pose, &s.nees_position, &s.nees_heading, &s.err2_x,
                              &s.err2_y, &s.err2_theta, &s.var_x, &s.var_y, &s.var_theta}) {
      text += ',' + v->ToText();
    }
    text += '\n';
  }
  return text;
}

McSeries SeriesFromCsv(const std::string& text, const std::string& where) {
  McSeries series;
  std::vector<McStepSums>& steps = series.mutable_steps();
  ReadCsv(text, kSeriesHeader, 14, where, [&](const std::vector<std::string_view>& f, const std::string& at) {
    McStepSums s;
    const std::optional<std::int64_t> step = ParseCount(f[0]);
    if (!step || *step != static_cast<std::int64_t>(steps.size())) {
      throw std::runtime_error(at + ": expected step " + std::to_string(steps.size()));
    }
    const std::optional<double> t = ParseNumber(f[1]);
    const std::optional<std::int64_t> runs = ParseCount(f[2]), valid = ParseCount(f[3]),
                                      saturated = ParseCount(f[4]);
    if (!t || !runs || !valid || !saturated) {
      throw std::runtime_error(at + ": expected time_s and three non-negative counts");
    }
    s.time_s = *t;
    s.runs = *runs;
    s.nees_valid = *valid;
    s.saturated = *saturated;
    ExactSum* sums[] = {&s.nees_pose, &s.nees_position, &s.nees_heading, &s.err2_x, &s.err2_y,
                        &s.err2_theta, &s.var_x, &s.var_y, &s.var_theta};
    for (int i = 0; i < 9; ++i) {
      const std::optional<ExactSum> v = ExactSum::FromText(f[5 + i]);
      if (!v) throw std::runtime_error(at + ": field " + std::to_string(6 + i) + ": expected an exact sum like 2:8000000000000000");
      *sums[i] = *v;
    }
    steps.push_back(s);
  });
  return series;
}

std::string ErrorSeriesToCsv(const RunErrorSeries& series) {
  std::string text = std::string(kErrorHeader) + "\n";
  for (std::size_t k = 0; k < series.steps.size(); ++k) {
    const RunErrorSeries::Step& s = series.steps[k];
    text += std::to_string(k);
    for (double v : {s.err_x_m, s.err_y_m, s.err_theta_rad, s.sigma_x_m, s.sigma_y_m, s.sigma_theta_rad}) {
      text += ',' + ExactNumber(v);
    }
    text += '\n';
  }
  return text;
}

RunErrorSeries ErrorSeriesFromCsv(const std::string& text, std::uint64_t seed,
                                  const std::string& where) {
  RunErrorSeries series;
  series.seed = seed;
  ReadCsv(text, kErrorHeader, 7, where, [&](const std::vector<std::string_view>& f, const std::string& at) {
    const std::optional<std::int64_t> step = ParseCount(f[0]);
    if (!step || *step != static_cast<std::int64_t>(series.steps.size())) {
      throw std::runtime_error(at + ": expected step " + std::to_string(series.steps.size()));
    }
    double v[6];
    for (int i = 0; i < 6; ++i) {
      const std::optional<double> x = ParseNumber(f[1 + i]);
      if (!x) throw std::runtime_error(at + ": field " + std::to_string(2 + i) + ": expected a number");
      v[i] = *x;
    }
    series.steps.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  });
  return series;
}

std::string ExactNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

std::optional<double> ParseNumber(std::string_view text) {
  if (text == "nan") return std::nan("");
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

}  // namespace irslam::app
