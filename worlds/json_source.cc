#include "worlds/json_source.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <string_view>
#include <vector>

#include "worlds/world_error.h"

namespace irslam::worlds {
namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

bool HasBom(const std::string& text) { return text.rfind(kUtf8Bom, 0) == 0; }

std::string Location(const std::string& source_name, const std::string& text, std::size_t byte) {
  const auto [line, column] = LineColumn(text, byte);
  return source_name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

// Byte offset of the first '[' or '{' nested deeper than kMaxJsonDepth, outside strings; a
// linear scan, so that nothing after it (parser, DOM, dump) ever recurses that deep.
std::optional<std::size_t> TooDeep(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  return std::nullopt;
}

// Builds the DOM like nlohmann's own parser, and keeps the JSON pointer of the value being
// read so that a syntax or overflow error can name where it happened.
class TrackingSax : public nlohmann::json_sax<Json> {
 public:
  explicit TrackingSax(Json& root) : dom_(root, /*allow_exceptions=*/false) {}

  bool null() override { return Value(dom_.null()); }
  bool boolean(bool v) override { return Value(dom_.boolean(v)); }
  bool number_integer(number_integer_t v) override { return Value(dom_.number_integer(v)); }
  bool number_unsigned(number_unsigned_t v) override { return Value(dom_.number_unsigned(v)); }
  bool number_float(number_float_t v, const string_t& s) override {
    return Value(dom_.number_float(v, s));
  }
  bool string(string_t& v) override { return Value(dom_.string(v)); }
  bool binary(binary_t& v) override { return Value(dom_.binary(v)); }
  bool start_object(std::size_t n) override {
    BeginValue();
    stack_.push_back({true, 0, "", {}});
    return dom_.start_object(n);
  }
  bool key(string_t& k) override {
    Level& level = stack_.back();
    level.key = k;
    // nlohmann keeps the last of repeated keys; a world file must not say two things.
    if (!level.seen.insert(k).second) {
      duplicate_path_ = Path();
      duplicate_key_ = k;
      return false;
    }
    return dom_.key(k);
  }
  bool end_object() override {
    stack_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) override {
    BeginValue();
    stack_.push_back({false, -1, "", {}});
    return dom_.start_array(n);
  }
  bool end_array() override {
    stack_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    error_position_ = position;
    error_token_ = last_token.size() > 40 ? last_token.substr(0, 37) + "..." : last_token;
    error_id_ = ex.id;
    // Strip nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: ".
    std::string what = ex.what();
    const std::size_t colon = what.rfind(": ");
    error_message_ = colon == std::string::npos ? what : what.substr(colon + 2);
    if (error_message_.size() > 200) error_message_ = error_message_.substr(0, 197) + "...";
    error_path_ = Path();
    return false;
  }

  std::size_t error_position() const { return error_position_; }
  const std::string& error_message() const { return error_message_; }
  const std::string& error_token() const { return error_token_; }
  const std::string& error_path() const { return error_path_; }
  int error_id() const { return error_id_; }
  const std::string& duplicate_path() const { return duplicate_path_; }
  const std::string& duplicate_key() const { return duplicate_key_; }

 private:
  struct Level {
    bool object;
    long long index;            // arrays: index of the current element
    std::string key;            // objects: the current key
    std::set<std::string> seen;  // objects: keys so far
  };

  void BeginValue() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }
  bool Value(bool ok) {
    BeginValue();
    return ok;
  }
  std::string Path() const {
    std::string path;
    for (const Level& level : stack_) {
      path += "/";
      if (!level.object) {
        path += std::to_string(std::max(level.index, 0LL));
      } else if (level.key.size() > 40) {
        path += level.key.substr(0, 37) + "...";
      } else {
        path += level.key;
      }
    }
    return path.empty() ? "/" : path;
  }

  // nlohmann's own DOM builder (what json::parse uses), so the tree is the same as parse's.
  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Level> stack_;
  std::size_t error_position_{0};
  std::string error_message_, error_token_, error_path_;
  std::string duplicate_path_, duplicate_key_;
  int error_id_{0};
};

// Walks JSON text that the parser accepted, without recursion: each step either descends
// into the member named by the next pointer segment or skips a whole value.
class PointerLocator {
 public:
  explicit PointerLocator(const std::string& text) : text_(text), i_(HasBom(text) ? 3 : 0) {}

  std::optional<std::size_t> Find(const std::string& pointer) {
    std::vector<std::string> segments;
    if (pointer != "/") {
      if (pointer.empty() || pointer[0] != '/') return std::nullopt;
      std::size_t begin = 1;
      while (true) {
        const std::size_t slash = pointer.find('/', begin);
        segments.push_back(pointer.substr(begin, slash - begin));
        if (slash == std::string::npos) break;
        begin = slash + 1;
      }
    }
    for (const std::string& segment : segments) {
      Space();
      if (i_ >= text_.size()) return std::nullopt;
      if (text_[i_] == '{') {
        if (!EnterMember(segment)) return std::nullopt;
      } else if (text_[i_] == '[') {
        if (!EnterElement(segment)) return std::nullopt;
      } else {
        return std::nullopt;
      }
    }
    Space();
    if (i_ >= text_.size()) return std::nullopt;
    return i_;
  }

 private:
  void Space() {
    while (i_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[i_]))) ++i_;
  }
  // At an opening quote: the decoded text (simple escapes; \uXXXX kept as written).
  std::string String() {
    std::string out;
    for (++i_; i_ < text_.size() && text_[i_] != '"'; ++i_) {
      if (text_[i_] == '\\' && i_ + 1 < text_.size()) {
        ++i_;
        const char c = text_[i_];
        out += c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c == 'b' ? '\b'
             : c == 'f' ? '\f' : c == 'u' ? '\\' : c;
        if (c == 'u') out += 'u';
      } else {
        out += text_[i_];
      }
    }
    ++i_;  // closing quote
    return out;
  }
  // Skips one value of any kind, counting brackets instead of recursing.
  void SkipValue() {
    Space();
    if (i_ >= text_.size()) return;
    const char first = text_[i_];
    if (first == '"') {
      String();
      return;
    }
    if (first != '[' && first != '{') {  // number, true, false, null
      while (i_ < text_.size() && std::string_view(",]} \t\r\n").find(text_[i_]) == std::string_view::npos) ++i_;
      return;
    }
    int depth = 0;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '"') {
        String();
        continue;
      }
      if (c == '[' || c == '{') {
        ++depth;
      } else if ((c == ']' || c == '}') && --depth == 0) {
        ++i_;
        return;
      }
      ++i_;
    }
  }
  // At '{': moves to the value of member `key`.
  bool EnterMember(const std::string& key) {
    ++i_;
    while (true) {
      Space();
      if (i_ >= text_.size() || text_[i_] == '}') return false;
      if (text_[i_] == ',') {
        ++i_;
        continue;
      }
      if (text_[i_] != '"') return false;
      const std::string name = String();
      Space();
      if (i_ >= text_.size() || text_[i_] != ':') return false;
      ++i_;
      if (name == key) return true;
      SkipValue();
    }
  }
  // At '[': moves to element `index`.
  bool EnterElement(const std::string& index_text) {
    if (index_text.empty() || index_text.size() > 18 ||
        !std::all_of(index_text.begin(), index_text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return false;
    }
    const long long index = std::stoll(index_text);
    ++i_;
    for (long long k = 0;; ++k) {
      Space();
      if (i_ >= text_.size() || text_[i_] == ']') return false;
      if (k == index) return true;
      SkipValue();
      Space();
      if (i_ < text_.size() && text_[i_] == ',') ++i_;
    }
  }

  const std::string& text_;
  std::size_t i_;
};

// Appends a shortened rendering of `v` to `out` until `out` holds about `budget` characters.
void AppendShort(const Json& v, std::string& out, std::size_t budget) {
  if (out.size() > budget) return;
  if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const Json& e : v) {
      if (out.size() > budget) break;
      if (!first) out += ",";
      first = false;
      AppendShort(e, out, budget);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [key, value] : v.items()) {
      if (out.size() > budget) break;
      if (!first) out += ",";
      first = false;
      out += Json(key.size() > 40 ? key.substr(0, 40) : key).dump();
      out += ":";
      AppendShort(value, out, budget);
    }
    out += '}';
  } else if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    out += Json(s.size() > budget ? s.substr(0, budget) : s).dump();
  } else {
    out += v.dump();
  }
}

}  // namespace

std::pair<int, int> LineColumn(const std::string& text, std::size_t byte) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

Json ParseJsonText(const std::string& text, const std::string& source_name) {
  if (text.size() > kMaxJsonBytes) {
    throw WorldError(source_name + ": expected a JSON file of at most " +
                     std::to_string(kMaxJsonBytes >> 20) + " MiB, got " +
                     std::to_string(text.size()) + " bytes");
  }
  if (const std::optional<std::size_t> deep = TooDeep(text)) {
    throw WorldError(Location(source_name, text, *deep) + "expected at most " +
                     std::to_string(kMaxJsonDepth) +
                     " levels of nested arrays and objects, got deeper nesting");
  }
  Json root;
  TrackingSax sax(root);
  // nlohmann skips a UTF-8 byte-order mark itself; its positions then still count from
  // the first byte of `text`.
  const bool ok = Json::sax_parse(text, &sax, Json::input_format_t::json, /*strict=*/true);
  if (!ok && !sax.duplicate_path().empty()) {
    throw WorldError(source_name + ": " + sax.duplicate_path() +
                     ": expected each key once per object, got \"" + sax.duplicate_key() +
                     "\" twice");
  }
  if (!ok) {
    std::string message =
        Location(source_name, text, sax.error_position() == 0 ? 0 : sax.error_position() - 1);
    if (sax.error_id() == 406) {  // out_of_range.406: a number that overflows a double
      message += sax.error_path() + ": expected a finite number, got " + sax.error_token();
    } else {
      message += "JSON syntax error near " + sax.error_path() + ": " + sax.error_message();
    }
    throw WorldError(message);
  }
  return root;
}

std::optional<std::size_t> LocateJsonPointer(const std::string& text, const std::string& pointer) {
  return PointerLocator(text).Find(pointer);
}

std::string DescribeJson(const Json& value) {
  if (value.is_null()) return "null";
  std::string text;
  AppendShort(value, text, 40);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  if (value.is_boolean()) return "boolean " + text;
  if (value.is_object()) return "an object " + text;
  return text;
}

}  // namespace irslam::worlds
