#include "scene/json.hpp"

#include "scene/limits.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "scene/enums.hpp"
#include "scene/image.hpp"
#include "scene/validate.hpp"

namespace rasterproof::scene {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxDiagnostics = 100;

// ---------------------------------------------------------------------------------------------
// Pre-scan: nesting depth and line/column of a byte offset (the parser itself is not recursive,
// but a document nested thousands deep is never a scene and is rejected before parsing).
struct DepthScan {
  int max_depth = 0;
  std::size_t too_deep_at = std::string_view::npos;
};

DepthScan scan_depth(std::string_view t) {
  DepthScan r;
  int depth = 0;
  bool in_string = false, escape = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (in_string) {
      if (escape)
        escape = false;
      else if (c == '\\')
        escape = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > r.max_depth) r.max_depth = depth;
      if (depth > kMaxJsonDepth && r.too_deep_at == std::string_view::npos) {
        r.too_deep_at = i;
        return r;
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return r;
}

std::string line_col(std::string_view t, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < t.size(); ++i) {
    if (t[i] == '\n')
      ++line, col = 1;
    else
      ++col;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// The parser's SAX events into a document (nlohmann's own DOM builder), keeping the JSON Pointer
// of the value being read: a key repeated in an object, and a number nlohmann cannot hold (its
// out_of_range 406), are reported at their pointer and position instead of the last key winning
// or an exception without either.
class PointerSax {
 public:
  explicit PointerSax(json& out) : dom_(out, false) {}
  std::string duplicate;  // pointer of the first repeated key
  std::string error_pointer, error_what;
  std::size_t error_byte = 0;
  bool failed = false;

  bool null() { return element() && dom_.null(); }
  bool boolean(bool v) { return element() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return element() && dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return element() && dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const std::string& t) { return element() && dom_.number_float(v, t); }
  bool string(std::string& v) { return element() && dom_.string(v); }
  bool binary(json::binary_t& v) { return element() && dom_.binary(v); }
  bool start_object(std::size_t n) {
    element();
    levels_.push_back({true, 0, {}, {}});
    return dom_.start_object(n);
  }
  bool key(std::string& k) {
    Level& l = levels_.back();
    if (!l.keys.insert(k).second && duplicate.empty()) duplicate = pointer(levels_.size() - 1) + "/" + escaped(k);
    l.key = k;
    return dom_.key(k);
  }
  bool end_object() {
    levels_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) {
    element();
    levels_.push_back({false, 0, {}, {}});
    return dom_.start_array(n);
  }
  bool end_array() {
    levels_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) {
    failed = true;
    error_byte = byte;
    // The value being read: in an array, the element after the last one begun.
    if (!levels_.empty() && !levels_.back().object)
      error_pointer = pointer(levels_.size() - 1) + "/" + std::to_string(levels_.back().next);
    else
      error_pointer = pointer(levels_.size());
    error_what = e.what();
    return false;
  }

 private:
  struct Level {
    bool object = false;
    std::size_t next = 0;  // arrays: the index of the next element
    std::string key;       // objects: the key being read
    std::set<std::string> keys;
  };
  // A value starts: in an array it is the next element.
  bool element() {
    if (!levels_.empty() && !levels_.back().object) ++levels_.back().next;
    return true;
  }
  static std::string escaped(const std::string& k) {
    std::string o;
    for (const char c : k) o += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return o;
  }
  // The pointer through the first `depth` levels, each at the value it is reading (an object's
  // key, an array's last element begun).
  std::string pointer(std::size_t depth) const {
    std::string p;
    for (std::size_t i = 0; i < depth; ++i) {
      const Level& l = levels_[i];
      if (l.object)
        p += "/" + escaped(l.key);
      else if (l.next > 0)
        p += "/" + std::to_string(l.next - 1);
    }
    return p;
  }
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<Level> levels_;
};

std::string type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "an unsupported value";
  }
}

std::string join_keys(std::initializer_list<std::string_view> keys) {
  std::string s;
  for (auto k : keys) {
    if (!s.empty()) s += ", ";
    s += k;
  }
  return s;
}

std::string escape_pointer_token(const std::string& k) {
  std::string o;
  for (char c : k) {
    if (c == '~')
      o += "~0";
    else if (c == '/')
      o += "~1";
    else
      o += c;
  }
  return o;
}

// ---------------------------------------------------------------------------------------------
// Reader: walks the document, fills the Scene, records diagnostics. Every read_* returns false
// (after recording a diagnostic) when the value is unusable; the caller keeps the default.
class Reader {
 public:
  std::vector<Diagnostic> errors;

  void error(const std::string& path, std::string msg) {
    if (errors.size() < kMaxDiagnostics)
      errors.push_back({path, std::move(msg)});
    else if (errors.size() == kMaxDiagnostics)
      errors.push_back({"", "too many errors; the rest are not shown"});
  }

  static std::string at(const std::string& path, std::string_view key) {
    return path + "/" + escape_pointer_token(std::string(key));
  }
  static std::string at(const std::string& path, std::size_t i) { return path + "/" + std::to_string(i); }

  // An object whose keys must come from `allowed`.
  bool object(const json& j, const std::string& path, std::initializer_list<std::string_view> allowed) {
    if (!j.is_object()) {
      error(path, "expected an object, got " + type_name(j));
      return false;
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (auto k : allowed) ok = ok || it.key() == k;
      if (!ok) error(at(path, it.key()), "unknown key \"" + it.key() + "\"; allowed keys: " + join_keys(allowed));
    }
    return true;
  }

  static const json* field(const json& obj, std::string_view key) {
    if (!obj.is_object()) return nullptr;
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  bool require(const json& obj, const std::string& path, std::string_view key, const char* what) {
    if (field(obj, key)) return true;
    error(at(path, key), std::string("missing; expected ") + what);
    return false;
  }

  // A float: a JSON number, or "nan"/"inf"/"-inf" where non-finite values are allowed.
  bool number(const json& j, const std::string& path, float& out, bool allow_nonfinite = false) {
    if (j.is_string()) {
      const std::string& s = j.get_ref<const std::string&>();
      if (s == "nan" || s == "inf" || s == "-inf") {
        if (!allow_nonfinite) {
          error(path, "expected a finite number, got \"" + s +
                          "\" (non-finite values are "
                          "allowed only in vertex attributes and model matrices)");
          return false;
        }
        out = s == "nan"
                  ? std::numeric_limits<float>::quiet_NaN()
                  : (s == "inf" ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
        return true;
      }
      error(path, "expected a number, got the string \"" + s.substr(0, 40) + "\"" +
                      (allow_nonfinite ? " (the only strings allowed are \"nan\", \"inf\", \"-inf\")" : ""));
      return false;
    }
    if (!j.is_number()) {
      error(path, "expected a number, got " + type_name(j));
      return false;
    }
    const double d = j.get<double>();
    // Values below FLT_MAX + half an ulp (2^103) round to a finite float (the shortest text of
    // FLT_MAX, 3.4028235e38, lies just above FLT_MAX itself).
    static const double kFloatLimit = double(std::numeric_limits<float>::max()) + std::ldexp(1.0, 103);
    if (!std::isfinite(d) || std::fabs(d) >= kFloatLimit) {
      error(path, "number out of the range of a 32-bit float (|x| <= 3.4028235e38)");
      return false;
    }
    out = static_cast<float>(d);
    return true;
  }

  bool number_in(const json& j, const std::string& path, float& out, double lo, double hi, const char* range_text) {
    float v;
    if (!number(j, path, v)) return false;
    if (!(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << "value " << v << " out of range; expected " << range_text;
      error(path, m.str());
      return false;
    }
    out = v;
    return true;
  }

  template <std::size_t N>
  bool vec(const json& j, const std::string& path, std::array<float, N>& out, bool allow_nonfinite = false) {
    if (!j.is_array()) {
      error(path, "expected " + std::to_string(N) + " numbers, got " + type_name(j));
      return false;
    }
    if (j.size() != N) {
      error(path, "expected " + std::to_string(N) + " numbers, got " + std::to_string(j.size()));
      return false;
    }
    bool ok = true;
    std::array<float, N> v{};
    for (std::size_t i = 0; i < N; ++i) ok = number(j[i], at(path, i), v[i], allow_nonfinite) && ok;
    if (ok) out = v;
    return ok;
  }

  template <std::size_t N>
  bool vec_range(const json& j, const std::string& path, std::array<float, N>& out, double lo, double hi,
                 const char* range_text) {
    std::array<float, N> v{};
    if (!vec(j, path, v)) return false;
    bool ok = true;
    for (std::size_t i = 0; i < N; ++i) {
      if (!(v[i] >= lo && v[i] <= hi)) {
        std::ostringstream m;
        m << "value " << v[i] << " out of range; expected " << range_text;
        error(at(path, i), m.str());
        ok = false;
      }
    }
    if (ok) out = v;
    return ok;
  }

  bool mat4(const json& j, const std::string& path, Mat4& out, bool allow_nonfinite) {
    if (!j.is_array() || j.size() != 4) {
      error(path, "expected a 4x4 matrix as 4 rows of 4 numbers, got " +
                      (j.is_array() ? std::to_string(j.size()) + " rows" : type_name(j)));
      return false;
    }
    Mat4 m{};
    bool ok = true;
    for (std::size_t r = 0; r < 4; ++r) ok = vec(j[r], at(path, r), m[r], allow_nonfinite) && ok;
    if (ok) out = m;
    return ok;
  }

  bool boolean(const json& j, const std::string& path, bool& out) {
    if (!j.is_boolean()) {
      error(path, "expected true or false, got " + type_name(j));
      return false;
    }
    out = j.get<bool>();
    return true;
  }

  bool uinteger(const json& j, const std::string& path, std::uint64_t lo, std::uint64_t hi, std::uint64_t& out) {
    if (!j.is_number_integer() && !(j.is_number_float() && j.get<double>() == std::floor(j.get<double>()))) {
      error(path, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                      (j.is_number() ? "a fraction" : type_name(j)));
      return false;
    }
    if (j.is_number_float()) {
      const double d = j.get<double>();
      if (!(d >= double(lo) && d <= double(hi))) {
        error(path, "integer out of range; expected [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return false;
      }
      out = std::uint64_t(d);
      return true;
    }
    if (j.is_number_integer() && !j.is_number_unsigned() && j.get<std::int64_t>() < 0) {
      error(path, "integer out of range; expected [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                      std::to_string(j.get<std::int64_t>()));
      return false;
    }
    const std::uint64_t v = j.get<std::uint64_t>();
    if (v < lo || v > hi) {
      error(path, "integer out of range; expected [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                      std::to_string(v));
      return false;
    }
    out = v;
    return true;
  }

  template <class T>
  bool uint_as(const json& j, const std::string& path, std::uint64_t lo, std::uint64_t hi, T& out) {
    std::uint64_t v;
    if (!uinteger(j, path, lo, hi, v)) return false;
    out = static_cast<T>(v);
    return true;
  }

  bool sinteger(const json& j, const std::string& path, std::int64_t lo, std::int64_t hi, std::int32_t& out) {
    if (!j.is_number_integer()) {
      error(path, "expected an integer, got " + (j.is_number() ? std::string("a fraction") : type_name(j)));
      return false;
    }
    std::int64_t v;
    if (j.is_number_unsigned()) {
      const std::uint64_t u = j.get<std::uint64_t>();
      v = u > std::uint64_t(hi) ? hi + 1 : std::int64_t(u);
    } else {
      v = j.get<std::int64_t>();
    }
    if (v < lo || v > hi) {
      error(path, "integer out of range; expected [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return false;
    }
    out = std::int32_t(v);
    return true;
  }

  bool string(const json& j, const std::string& path, std::string& out) {
    if (!j.is_string()) {
      error(path, "expected a string, got " + type_name(j));
      return false;
    }
    out = j.get<std::string>();
    return true;
  }

  template <class E>
  bool enumeration(const json& j, const std::string& path, E& out) {
    if (!j.is_string()) {
      error(path, "expected one of " + allowed_names<E>() + ", got " + type_name(j));
      return false;
    }
    auto v = enum_from_string<E>(j.get_ref<const std::string&>());
    if (!v) {
      error(path,
            "unknown value \"" + j.get<std::string>().substr(0, 40) + "\"; expected one of " + allowed_names<E>());
      return false;
    }
    out = *v;
    return true;
  }

  // Optional member helpers: read if present.
  template <class F>
  void opt(const json& obj, const std::string& path, std::string_view key, F&& f) {
    if (const json* v = field(obj, key)) f(*v, at(path, key));
  }

  // ---- blocks ----
  void framebuffer(const json& j, const std::string& p, Framebuffer& fb) {
    if (!object(j, p, {"width", "height", "color", "depth", "stencil", "samples", "clear"})) return;
    const std::string dims = "[1, " + std::to_string(kMaxFramebufferDim) + "]";
    opt(j, p, "width", [&](const json& v, const std::string& q) { uint_as(v, q, 1, kMaxFramebufferDim, fb.width); });
    opt(j, p, "height", [&](const json& v, const std::string& q) { uint_as(v, q, 1, kMaxFramebufferDim, fb.height); });
    opt(j, p, "color", [&](const json& v, const std::string& q) { enumeration(v, q, fb.color); });
    opt(j, p, "depth", [&](const json& v, const std::string& q) {
      if (v.is_boolean())
        fb.depth = v.get<bool>() ? DepthFormat::d24 : DepthFormat::none;
      else
        enumeration(v, q, fb.depth);
    });
    opt(j, p, "stencil", [&](const json& v, const std::string& q) { boolean(v, q, fb.stencil); });
    opt(j, p, "samples", [&](const json& v, const std::string& q) {
      std::uint32_t s = 1;
      if (uint_as(v, q, 1, 64, s)) {
        if (s != 1 && s != 2 && s != 4 && s != 8 && s != 16)
          error(q, "expected 1, 2, 4, 8 or 16 samples, got " + std::to_string(s));
        else
          fb.samples = s;
      }
    });
    opt(j, p, "clear", [&](const json& c, const std::string& q) {
      if (!object(c, q, {"color", "depth", "stencil"})) return;
      opt(c, q, "color", [&](const json& v, const std::string& r) { vec(v, r, fb.clear.color); });
      opt(c, q, "depth", [&](const json& v, const std::string& r) {
        number_in(v, r, fb.clear.depth, 0.0, 1.0, "[0, 1] (VkClearDepthStencilValue)");
      });
      opt(c, q, "stencil", [&](const json& v, const std::string& r) { uint_as(v, r, 0, 255, fb.clear.stencil); });
    });
  }

  void viewport(const json& j, const std::string& p, Viewport& vp, const Framebuffer& fb) {
    vp.width = float(fb.width);
    vp.height = float(fb.height);
    if (!object(j, p, {"x", "y", "width", "height", "min_depth", "max_depth"})) return;
    // viewportBoundsRange is at least [-32768, 32767] and maxViewportDimensions at least 4096;
    // the model admits the largest framebuffer.
    const char* bounds = "[-32768, 32767] (viewportBoundsRange)";
    opt(j, p, "x", [&](const json& v, const std::string& q) { number_in(v, q, vp.x, -32768, 32767, bounds); });
    opt(j, p, "y", [&](const json& v, const std::string& q) { number_in(v, q, vp.y, -32768, 32767, bounds); });
    opt(j, p, "width", [&](const json& v, const std::string& q) {
      float w;
      if (number_in(v, q, w, 0, kMaxFramebufferDim, "(0, 16384]")) {
        if (w > 0)
          vp.width = w;
        else
          error(q, "viewport width must be greater than 0");
      }
    });
    opt(j, p, "height", [&](const json& v, const std::string& q) {
      float h;
      if (number_in(v, q, h, -double(kMaxFramebufferDim), kMaxFramebufferDim,
                    "[-16384, 16384], not 0 (negative flips y)")) {
        if (h != 0)
          vp.height = h;
        else
          error(q, "viewport height must not be 0");
      }
    });
    const char* dr = "[0, 1] (without VK_EXT_depth_range_unrestricted)";
    opt(j, p, "min_depth", [&](const json& v, const std::string& q) { number_in(v, q, vp.min_depth, 0, 1, dr); });
    opt(j, p, "max_depth", [&](const json& v, const std::string& q) { number_in(v, q, vp.max_depth, 0, 1, dr); });
  }

  void scissor(const json& j, const std::string& p, Scissor& sc, const Framebuffer& fb) {
    sc.width = fb.width;
    sc.height = fb.height;
    if (!object(j, p, {"x", "y", "width", "height"})) return;
    opt(j, p, "x", [&](const json& v, const std::string& q) { sinteger(v, q, 0, kMaxFramebufferDim, sc.x); });
    opt(j, p, "y", [&](const json& v, const std::string& q) { sinteger(v, q, 0, kMaxFramebufferDim, sc.y); });
    opt(j, p, "width", [&](const json& v, const std::string& q) { uint_as(v, q, 0, kMaxFramebufferDim, sc.width); });
    opt(j, p, "height", [&](const json& v, const std::string& q) { uint_as(v, q, 0, kMaxFramebufferDim, sc.height); });
  }

  void camera(const json& j, const std::string& p, Camera& cam) {
    if (!object(j, p, {"view", "projection"})) return;
    opt(j, p, "view", [&](const json& v, const std::string& q) {
      if (!v.is_object()) {
        error(q, "expected an object with eye/target/up or matrix, got " + type_name(v));
        return;
      }
      if (field(v, "matrix")) {
        if (!object(v, q, {"matrix"})) return;
        Mat4 m = kIdentity;
        if (mat4(v["matrix"], at(q, "matrix"), m, false)) cam.view = m;
        return;
      }
      if (!object(v, q, {"eye", "target", "up", "matrix"})) return;
      LookAt la;
      opt(v, q, "eye", [&](const json& x, const std::string& r) { vec(x, r, la.eye); });
      opt(v, q, "target", [&](const json& x, const std::string& r) { vec(x, r, la.target); });
      opt(v, q, "up", [&](const json& x, const std::string& r) { vec(x, r, la.up); });
      cam.view = la;
    });
    opt(j, p, "projection", [&](const json& v, const std::string& q) {
      if (!object(v, q, {"perspective", "ortho", "matrix"})) return;
      if (v.size() != 1) {
        error(q, "expected exactly one of perspective, ortho or matrix");
        return;
      }
      if (const json* m = field(v, "matrix")) {
        Mat4 mm = kIdentity;
        if (mat4(*m, at(q, "matrix"), mm, false)) cam.projection = mm;
      } else if (const json* ps = field(v, "perspective")) {
        const std::string r = at(q, "perspective");
        Perspective pp;
        if (!object(*ps, r, {"fovy_deg", "aspect", "near", "far"})) return;
        opt(*ps, r, "fovy_deg", [&](const json& x, const std::string& s) {
          if (number(x, s, pp.fovy_deg) && !(pp.fovy_deg > 0 && pp.fovy_deg < 180))
            error(s, "expected a field of view in (0, 180) degrees");
        });
        opt(*ps, r, "aspect", [&](const json& x, const std::string& s) {
          if (number(x, s, pp.aspect) && !(pp.aspect > 0)) error(s, "expected an aspect ratio > 0");
        });
        opt(*ps, r, "near", [&](const json& x, const std::string& s) {
          if (number(x, s, pp.near) && !(pp.near > 0)) error(s, "expected near > 0");
        });
        opt(*ps, r, "far", [&](const json& x, const std::string& s) { number(x, s, pp.far); });
        if (!(pp.far > pp.near)) error(at(r, "far"), "expected far > near");
        cam.projection = pp;
      } else if (const json* os = field(v, "ortho")) {
        const std::string r = at(q, "ortho");
        Ortho o;
        if (!object(*os, r, {"left", "right", "bottom", "top", "near", "far"})) return;
        opt(*os, r, "left", [&](const json& x, const std::string& s) { number(x, s, o.left); });
        opt(*os, r, "right", [&](const json& x, const std::string& s) { number(x, s, o.right); });
        opt(*os, r, "bottom", [&](const json& x, const std::string& s) { number(x, s, o.bottom); });
        opt(*os, r, "top", [&](const json& x, const std::string& s) { number(x, s, o.top); });
        opt(*os, r, "near", [&](const json& x, const std::string& s) { number(x, s, o.near); });
        opt(*os, r, "far", [&](const json& x, const std::string& s) { number(x, s, o.far); });
        if (o.right == o.left) error(at(r, "right"), "expected right != left");
        if (o.top == o.bottom) error(at(r, "top"), "expected top != bottom");
        if (o.far == o.near) error(at(r, "far"), "expected far != near");
        cam.projection = o;
      }
    });
  }

  void light(const json& j, const std::string& p, Light& l) {
    if (!j.is_object()) {
      error(p, "expected an object, got " + type_name(j));
      return;
    }
    if (!require(j, p, "type", "one of \"ambient\", \"directional\", \"point\" or \"spot\"")) return;
    if (!enumeration(j["type"], at(p, "type"), l.type)) return;
    switch (l.type) {
      case LightType::ambient: object(j, p, {"type", "color"}); break;
      case LightType::directional: object(j, p, {"type", "color", "direction"}); break;
      case LightType::point: object(j, p, {"type", "color", "position", "attenuation"}); break;
      case LightType::spot:
        object(j, p, {"type", "color", "position", "direction", "attenuation", "exponent", "cutoff_deg"});
        break;
    }
    opt(j, p, "color", [&](const json& v, const std::string& q) { vec_range(v, q, l.color, 0, 1e6, "[0, 1e6]"); });
    opt(j, p, "position", [&](const json& v, const std::string& q) { vec(v, q, l.position); });
    opt(j, p, "direction", [&](const json& v, const std::string& q) {
      if (vec(v, q, l.direction) && l.direction == Vec3{0, 0, 0}) error(q, "expected a non-zero direction");
    });
    opt(j, p, "attenuation", [&](const json& v, const std::string& q) {
      Vec3 a{};
      if (vec_range(v, q, a, 0, 1e30, "coefficients >= 0")) {
        if (a == Vec3{0, 0, 0})
          error(q, "expected at least one non-zero coefficient [c1, c2, c3]");
        else
          l.attenuation = a;
      }
    });
    opt(j, p, "exponent",
        [&](const json& v, const std::string& q) { number_in(v, q, l.exponent, 0, 1e4, "[0, 10000]"); });
    opt(j, p, "cutoff_deg", [&](const json& v, const std::string& q) {
      float c;
      if (number_in(v, q, c, 0, 180, "[0, 90] degrees, or 180 for no cone")) {
        if (c > 90 && c != 180)
          error(q, "expected [0, 90] degrees, or 180 for no cone");
        else
          l.cutoff_deg = c;
      }
    });
  }

  void material(const json& j, const std::string& p, Material& m) {
    if (!object(j, p, {"ambient", "diffuse", "specular", "shininess", "alpha"})) return;
    const char* r = "[0, 1e6]";
    opt(j, p, "ambient", [&](const json& v, const std::string& q) { vec_range(v, q, m.ambient, 0, 1e6, r); });
    opt(j, p, "diffuse", [&](const json& v, const std::string& q) { vec_range(v, q, m.diffuse, 0, 1e6, r); });
    opt(j, p, "specular", [&](const json& v, const std::string& q) { vec_range(v, q, m.specular, 0, 1e6, r); });
    opt(j, p, "shininess",
        [&](const json& v, const std::string& q) { number_in(v, q, m.shininess, 0, 1e4, "[0, 10000]"); });
    opt(j, p, "alpha", [&](const json& v, const std::string& q) { number_in(v, q, m.alpha, 0, 1, "[0, 1]"); });
  }

  bool texel_list(const json& j, const std::string& p, std::vector<Vec4>& out) {
    if (!j.is_array()) {
      error(p, "expected an array of RGBA texels, got " + type_name(j));
      return false;
    }
    if (j.size() > kMaxTextureTexels) {
      error(p, "too many texels (" + std::to_string(j.size()) + ")");
      return false;
    }
    out.resize(j.size());
    bool ok = true;
    for (std::size_t i = 0; i < j.size() && errors.size() < kMaxDiagnostics; ++i)
      ok = vec_range(j[i], at(p, i), out[i], -1e30, 1e30, "a finite number") && ok;
    return ok;
  }

  void texture(const json& j, const std::string& p, Texture& t) {
    if (!object(j, p, {"width", "height", "format", "generate", "data", "file", "pass", "aspect", "mipmaps"})) return;
    // File and pass textures take their size from the file or the pass when it is not declared.
    const bool has_file = field(j, "file") != nullptr || field(j, "pass") != nullptr;
    opt(j, p, "width", [&](const json& v, const std::string& q) { uint_as(v, q, 1, kMaxTextureDim, t.width); });
    opt(j, p, "height", [&](const json& v, const std::string& q) { uint_as(v, q, 1, kMaxTextureDim, t.height); });
    if (!has_file) {
      if (!field(j, "width")) error(at(p, "width"), "missing; expected the width in texels");
      if (!field(j, "height")) error(at(p, "height"), "missing; expected the height in texels");
    } else {
      // 0 = not declared (parse_scene fills it in).
      if (!field(j, "width")) t.width = 0;
      if (!field(j, "height")) t.height = 0;
    }
    opt(j, p, "format", [&](const json& v, const std::string& q) { enumeration(v, q, t.format); });
    const int sources = int(field(j, "generate") != nullptr) + int(field(j, "data") != nullptr) +
                        int(field(j, "file") != nullptr) + int(field(j, "pass") != nullptr);
    if (sources != 1) {
      error(p, "expected exactly one texel source: generate, data, file or pass");
      return;
    }
    if (const json* g = field(j, "generate")) {
      const std::string q = at(p, "generate");
      if (!object(*g, q, {"checker", "gradient", "texel_ids"})) return;
      if (g->size() != 1) {
        error(q, "expected exactly one of checker, gradient or texel_ids");
        return;
      }
      if (const json* c = field(*g, "checker")) {
        const std::string r = at(q, "checker");
        Checker ck;
        if (object(*c, r, {"size", "a", "b"})) {
          opt(*c, r, "size", [&](const json& v, const std::string& s) { uint_as(v, s, 1, kMaxTextureDim, ck.size); });
          opt(*c, r, "a", [&](const json& v, const std::string& s) { vec_range(v, s, ck.a, 0, 1, "[0, 1]"); });
          opt(*c, r, "b", [&](const json& v, const std::string& s) { vec_range(v, s, ck.b, 0, 1, "[0, 1]"); });
        }
        t.source = ck;
      } else if (const json* gr = field(*g, "gradient")) {
        const std::string r = at(q, "gradient");
        Gradient gd;
        if (object(*gr, r, {"from", "to", "axis"})) {
          opt(*gr, r, "from", [&](const json& v, const std::string& s) { vec_range(v, s, gd.from, 0, 1, "[0, 1]"); });
          opt(*gr, r, "to", [&](const json& v, const std::string& s) { vec_range(v, s, gd.to, 0, 1, "[0, 1]"); });
          opt(*gr, r, "axis", [&](const json& v, const std::string& s) {
            enumeration(v, s, gd.axis);
            if (gd.axis == Axis::z) error(s, "expected \"x\" or \"y\" for a 2-D texture");
          });
        }
        t.source = gd;
      } else if (const json* ti = field(*g, "texel_ids")) {
        if (!(ti->is_object() && ti->empty()) && !(ti->is_boolean() && ti->get<bool>()))
          error(at(q, "texel_ids"), "expected {} or true");
        t.source = TexelIds{};
      } else {
        error(q, "expected one of checker, gradient or texel_ids");
      }
    } else if (const json* d = field(j, "data")) {
      TexelData td;
      texel_list(*d, at(p, "data"), td.texels);
      t.source = std::move(td);
    } else if (const json* ps = field(j, "pass")) {
      std::string name;
      PassOutput po;
      if (string(*ps, at(p, "pass"), name)) po.pass = name;
      opt(j, p, "aspect", [&](const json& v, const std::string& q) { enumeration(v, q, po.aspect); });
      t.source = std::move(po);
    } else {
      std::string path;
      if (string(j["file"], at(p, "file"), path)) {
        if (path.empty()) error(at(p, "file"), "expected a non-empty file path");
        t.source = TexelFile{path};
      }
    }
    if (field(j, "aspect") && !field(j, "pass")) error(at(p, "aspect"), "aspect applies to a pass texture only");
    opt(j, p, "mipmaps", [&](const json& v, const std::string& q) {
      if (v.is_string()) {
        MipmapSource m;
        if (enumeration(v, q, m)) {
          if (m == MipmapSource::levels)
            error(q, "give the levels as an array of texel arrays instead of \"levels\"");
          else
            t.mipmaps = m;
        }
      } else if (v.is_array()) {
        t.mipmaps = MipmapSource::levels;
        t.levels.resize(v.size());
        if (v.size() > 15) error(q, "too many mip levels (" + std::to_string(v.size()) + "); at most 15");
        for (std::size_t i = 0; i < v.size() && i < 15; ++i) texel_list(v[i], at(q, i), t.levels[i].texels);
      } else {
        error(q, "expected \"none\", \"generate\" or an array of levels 1.. (texel arrays), got " + type_name(v));
      }
    });
  }

  void sampler(const json& j, const std::string& p, Sampler& s) {
    if (!object(j, p, {"address", "border", "mag", "min", "mip", "lod_bias", "min_lod", "max_lod", "anisotropy"}))
      return;
    opt(j, p, "address", [&](const json& v, const std::string& q) {
      if (v.is_string()) {
        AddressMode a;
        if (enumeration(v, q, a)) s.address = {a, a};
      } else if (v.is_array() && v.size() == 2) {
        enumeration(v[0], at(q, 0), s.address[0]);
        enumeration(v[1], at(q, 1), s.address[1]);
      } else {
        error(q, "expected an address mode or [u, v] address modes, got " +
                     (v.is_array() ? std::to_string(v.size()) + " entries" : type_name(v)));
      }
    });
    opt(j, p, "border", [&](const json& v, const std::string& q) { vec_range(v, q, s.border, 0, 1, "[0, 1]"); });
    opt(j, p, "mag", [&](const json& v, const std::string& q) { enumeration(v, q, s.mag); });
    opt(j, p, "min", [&](const json& v, const std::string& q) { enumeration(v, q, s.min); });
    opt(j, p, "mip", [&](const json& v, const std::string& q) { enumeration(v, q, s.mip); });
    // maxSamplerLodBias is at least 2; the model allows the range lavapipe and most GPUs report.
    opt(j, p, "lod_bias", [&](const json& v, const std::string& q) {
      number_in(v, q, s.lod_bias, -16, 16, "[-16, 16] (maxSamplerLodBias)");
    });
    opt(j, p, "min_lod",
        [&](const json& v, const std::string& q) { number_in(v, q, s.min_lod, 0, 1000, "[0, 1000]"); });
    opt(j, p, "max_lod",
        [&](const json& v, const std::string& q) { number_in(v, q, s.max_lod, 0, 1000, "[0, 1000]"); });
    if (s.max_lod < s.min_lod) error(at(p, "max_lod"), "expected max_lod >= min_lod");
    opt(j, p, "anisotropy", [&](const json& v, const std::string& q) {
      number_in(v, q, s.anisotropy, 1, 16, "[1, 16] (maxSamplerAnisotropy; 1 = off)");
    });
  }

  void compare(const json& j, const std::string& p, CompareOp& c) { enumeration(j, p, c); }

  void stencil_face(const json& j, const std::string& p, StencilFace& f) {
    if (!object(j, p, {"fail", "pass", "depth_fail", "compare", "compare_mask", "write_mask", "reference"})) return;
    opt(j, p, "fail", [&](const json& v, const std::string& q) { enumeration(v, q, f.fail); });
    opt(j, p, "pass", [&](const json& v, const std::string& q) { enumeration(v, q, f.pass); });
    opt(j, p, "depth_fail", [&](const json& v, const std::string& q) { enumeration(v, q, f.depth_fail); });
    opt(j, p, "compare", [&](const json& v, const std::string& q) { enumeration(v, q, f.compare); });
    opt(j, p, "compare_mask", [&](const json& v, const std::string& q) { uint_as(v, q, 0, 255, f.compare_mask); });
    opt(j, p, "write_mask", [&](const json& v, const std::string& q) { uint_as(v, q, 0, 255, f.write_mask); });
    opt(j, p, "reference", [&](const json& v, const std::string& q) { uint_as(v, q, 0, 255, f.reference); });
  }

  void blend_eq(const json& j, const std::string& p, BlendEquation& e) {
    if (!object(j, p, {"src", "dst", "op"})) return;
    opt(j, p, "src", [&](const json& v, const std::string& q) { enumeration(v, q, e.src); });
    opt(j, p, "dst", [&](const json& v, const std::string& q) { enumeration(v, q, e.dst); });
    opt(j, p, "op", [&](const json& v, const std::string& q) { enumeration(v, q, e.op); });
  }

  void state(const json& j, const std::string& p, State& s) {
    if (!object(j, p,
                {"cull", "front_face", "polygon_mode", "provoking_vertex", "interpolation", "line_width", "point_size",
                 "depth", "stencil", "alpha_test", "blend", "write_mask"}))
      return;
    opt(j, p, "cull", [&](const json& v, const std::string& q) { enumeration(v, q, s.cull); });
    opt(j, p, "front_face", [&](const json& v, const std::string& q) { enumeration(v, q, s.front_face); });
    opt(j, p, "polygon_mode", [&](const json& v, const std::string& q) { enumeration(v, q, s.polygon_mode); });
    opt(j, p, "provoking_vertex", [&](const json& v, const std::string& q) { enumeration(v, q, s.provoking_vertex); });
    opt(j, p, "interpolation", [&](const json& v, const std::string& q) { enumeration(v, q, s.interpolation); });
    // lineWidthRange / pointSizeRange: the model admits (0, 64] pixels.
    opt(j, p, "line_width", [&](const json& v, const std::string& q) {
      float w;
      if (number_in(v, q, w, 0, 64, "(0, 64] pixels (lineWidthRange)")) {
        if (w > 0)
          s.line_width = w;
        else
          error(q, "expected a line width > 0");
      }
    });
    opt(j, p, "point_size", [&](const json& v, const std::string& q) {
      float w;
      if (number_in(v, q, w, 0, 64, "(0, 64] pixels (pointSizeRange)")) {
        if (w > 0)
          s.point_size = w;
        else
          error(q, "expected a point size > 0");
      }
    });
    opt(j, p, "depth", [&](const json& v, const std::string& q) {
      DepthState d;
      if (object(v, q, {"test", "write", "compare", "bias", "clamp"})) {
        opt(v, q, "test", [&](const json& x, const std::string& r) { boolean(x, r, d.test); });
        opt(v, q, "write", [&](const json& x, const std::string& r) { boolean(x, r, d.write); });
        opt(v, q, "compare", [&](const json& x, const std::string& r) { compare(x, r, d.compare); });
        opt(v, q, "clamp", [&](const json& x, const std::string& r) { boolean(x, r, d.clamp); });
        opt(v, q, "bias", [&](const json& x, const std::string& r) {
          DepthBias b;
          if (object(x, r, {"constant", "slope", "clamp"})) {
            opt(x, r, "constant", [&](const json& y, const std::string& t) { number(y, t, b.constant); });
            opt(x, r, "slope", [&](const json& y, const std::string& t) { number(y, t, b.slope); });
            opt(x, r, "clamp", [&](const json& y, const std::string& t) { number(y, t, b.clamp); });
          }
          d.bias = b;
        });
      }
      s.depth = d;
    });
    opt(j, p, "stencil", [&](const json& v, const std::string& q) {
      StencilState st;
      if (object(v, q, {"front", "back"})) {
        opt(v, q, "front", [&](const json& x, const std::string& r) { stencil_face(x, r, st.front); });
        if (field(v, "back"))
          stencil_face(v["back"], at(q, "back"), st.back);
        else
          st.back = st.front;  // one face given: both faces use it
      }
      s.stencil = st;
    });
    opt(j, p, "alpha_test", [&](const json& v, const std::string& q) {
      AlphaTest a;
      if (object(v, q, {"compare", "reference"})) {
        opt(v, q, "compare", [&](const json& x, const std::string& r) { compare(x, r, a.compare); });
        opt(v, q, "reference",
            [&](const json& x, const std::string& r) { number_in(x, r, a.reference, -1e30, 1e30, "a finite number"); });
      }
      s.alpha_test = a;
    });
    opt(j, p, "blend", [&](const json& v, const std::string& q) {
      Blend b;
      if (object(v, q, {"color", "alpha", "constant"})) {
        opt(v, q, "color", [&](const json& x, const std::string& r) { blend_eq(x, r, b.color); });
        if (field(v, "alpha"))
          blend_eq(v["alpha"], at(q, "alpha"), b.alpha);
        else
          b.alpha = b.color;  // one equation given: colour and alpha use it
        opt(v, q, "constant", [&](const json& x, const std::string& r) { vec(x, r, b.constant); });
      }
      s.blend = b;
    });
    opt(j, p, "write_mask", [&](const json& v, const std::string& q) {
      std::string m;
      if (!string(v, q, m)) return;
      ColorWriteMask w{false, false, false, false};
      for (char c : m) {
        bool* slot = c == 'r' ? &w.r : c == 'g' ? &w.g : c == 'b' ? &w.b : c == 'a' ? &w.a : nullptr;
        if (!slot || *slot) {
          error(q, "expected a subset of \"rgba\" (each letter at most once), got \"" + m.substr(0, 10) + "\"");
          return;
        }
        *slot = true;
      }
      s.write_mask = w;
    });
  }

  template <std::size_t N>
  void attribute(const json& j, const std::string& p, std::vector<std::array<float, N>>& out, std::size_t min_n = N) {
    if (!j.is_array()) {
      error(p, "expected an array with one entry per vertex, got " + type_name(j));
      return;
    }
    if (j.size() > kMaxVerticesPerDraw) {
      error(p, "too many vertices (" + std::to_string(j.size()) + "); at most " + std::to_string(kMaxVerticesPerDraw));
      return;
    }
    out.resize(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (errors.size() >= kMaxDiagnostics) return;
      const json& e = j[i];
      if (min_n != N && e.is_array() && e.size() == min_n) {  // object positions: (x, y, z)
        std::array<float, N> v{};
        v[N - 1] = 1.0f;
        bool ok = true;
        for (std::size_t k = 0; k < min_n; ++k) ok = number(e[k], at(at(p, i), k), v[k], true) && ok;
        if (ok) out[i] = v;
        continue;
      }
      if (e.is_array() && e.size() != N) {
        error(at(p, i), "expected " + (min_n != N ? std::to_string(min_n) + " or " : std::string()) +
                            std::to_string(N) + " numbers, got " + std::to_string(e.size()));
        continue;
      }
      vec(e, at(p, i), out[i], true);
    }
  }

  void vertices(const json& j, const std::string& p, Vertices& v, Space space) {
    if (!object(j, p, {"position", "color", "normal", "uv", "world_position", "tangent"})) return;
    if (!require(j, p, "position", "an array of positions")) return;
    attribute<4>(j["position"], at(p, "position"), v.position, space == Space::object ? 3 : 4);
    opt(j, p, "color", [&](const json& x, const std::string& q) { attribute<4>(x, q, v.color); });
    opt(j, p, "normal", [&](const json& x, const std::string& q) { attribute<3>(x, q, v.normal); });
    opt(j, p, "uv", [&](const json& x, const std::string& q) { attribute<2>(x, q, v.uv); });
    opt(j, p, "world_position", [&](const json& x, const std::string& q) { attribute<3>(x, q, v.world_position); });
    opt(j, p, "tangent", [&](const json& x, const std::string& q) { attribute<3>(x, q, v.tangent); });
  }

  void shading(const json& j, const std::string& p, Shading& s) {
    if (!object(j, p, {"model", "reflection", "material", "normals"})) return;
    opt(j, p, "model", [&](const json& v, const std::string& q) { enumeration(v, q, s.model); });
    opt(j, p, "reflection", [&](const json& v, const std::string& q) { enumeration(v, q, s.reflection); });
    opt(j, p, "material", [&](const json& v, const std::string& q) { string(v, q, s.material); });
    opt(j, p, "normals", [&](const json& v, const std::string& q) { enumeration(v, q, s.normals); });
  }

  void texture_binding(const json& j, const std::string& p, TextureBinding& t) {
    if (!object(j, p, {"texture", "sampler", "function", "projector"})) return;
    if (require(j, p, "texture", "the name of a texture")) string(j["texture"], at(p, "texture"), t.texture);
    if (require(j, p, "sampler", "the name of a sampler")) string(j["sampler"], at(p, "sampler"), t.sampler);
    opt(j, p, "function", [&](const json& v, const std::string& q) { enumeration(v, q, t.function); });
    opt(j, p, "projector", [&](const json& v, const std::string& q) {
      if (v.is_string()) {
        enumeration(v, q, t.projector.type);
        return;
      }
      if (!object(v, q, {"type", "input", "axis"})) return;
      opt(v, q, "type", [&](const json& x, const std::string& r) { enumeration(x, r, t.projector.type); });
      opt(v, q, "input", [&](const json& x, const std::string& r) { enumeration(x, r, t.projector.input); });
      opt(v, q, "axis", [&](const json& x, const std::string& r) { enumeration(x, r, t.projector.axis); });
    });
  }

  void height_map(const json& j, const std::string& p, HeightMap& d) {
    if (!object(j, p, {"texture", "sampler", "scale"})) return;
    if (require(j, p, "texture", "the name of a texture")) string(j["texture"], at(p, "texture"), d.texture);
    if (require(j, p, "sampler", "the name of a sampler")) string(j["sampler"], at(p, "sampler"), d.sampler);
    opt(j, p, "scale",
        [&](const json& v, const std::string& q) { number_in(v, q, d.scale, -1e3, 1e3, "[-1000, 1000]"); });
  }

  void shadow(const json& j, const std::string& p, Shadow& d) {
    if (!object(j, p, {"texture", "sampler", "light", "bias", "matrix"})) return;
    if (require(j, p, "texture", "the name of a texture")) string(j["texture"], at(p, "texture"), d.texture);
    if (require(j, p, "sampler", "the name of a sampler")) string(j["sampler"], at(p, "sampler"), d.sampler);
    opt(j, p, "light", [&](const json& v, const std::string& q) { uint_as(v, q, 0, kMaxLights - 1, d.light); });
    opt(j, p, "bias", [&](const json& v, const std::string& q) { number_in(v, q, d.bias, -1, 1, "[-1, 1]"); });
    opt(j, p, "matrix", [&](const json& v, const std::string& q) {
      Mat4 m = kIdentity;
      if (mat4(v, q, m, false)) d.matrix = m;
    });
  }

  void draw(const json& j, const std::string& p, Draw& d) {
    if (!object(j, p,
                {"topology", "space", "model", "vertices", "indices", "state", "shading", "texture", "displacement",
                 "bump", "shadow"}))
      return;
    opt(j, p, "topology", [&](const json& v, const std::string& q) { enumeration(v, q, d.topology); });
    opt(j, p, "space", [&](const json& v, const std::string& q) { enumeration(v, q, d.space); });
    opt(j, p, "model", [&](const json& v, const std::string& q) {
      Mat4 m = kIdentity;
      if (mat4(v, q, m, true)) d.model = m;
    });
    if (require(j, p, "vertices", "an object with at least \"position\""))
      vertices(j["vertices"], at(p, "vertices"), d.vertices, d.space);
    opt(j, p, "indices", [&](const json& v, const std::string& q) {
      if (!v.is_array()) {
        error(q, "expected an array of vertex indices, got " + type_name(v));
        return;
      }
      if (v.size() > kMaxIndicesPerDraw) {
        error(q, "too many indices (" + std::to_string(v.size()) + ")");
        return;
      }
      std::vector<std::uint32_t> idx(v.size());
      for (std::size_t i = 0; i < v.size() && errors.size() < kMaxDiagnostics; ++i)
        uint_as(v[i], at(q, i), 0, 0xfffffffeu, idx[i]);
      d.indices = std::move(idx);
    });
    opt(j, p, "state", [&](const json& v, const std::string& q) { state(v, q, d.state); });
    opt(j, p, "shading", [&](const json& v, const std::string& q) {
      Shading s;
      shading(v, q, s);
      d.shading = s;
    });
    opt(j, p, "texture", [&](const json& v, const std::string& q) {
      TextureBinding t;
      texture_binding(v, q, t);
      d.texture = t;
    });
    opt(j, p, "displacement", [&](const json& v, const std::string& q) {
      HeightMap m;
      height_map(v, q, m);
      d.displacement = m;
    });
    opt(j, p, "bump", [&](const json& v, const std::string& q) {
      HeightMap m;
      height_map(v, q, m);
      d.bump = m;
    });
    opt(j, p, "shadow", [&](const json& v, const std::string& q) {
      Shadow m;
      shadow(v, q, m);
      d.shadow = m;
    });
  }

  template <class T, class F>
  void named_map(const json& j, const std::string& p, std::map<std::string, T>& out, F&& read_one) {
    if (!j.is_object()) {
      error(p, "expected an object of named entries, got " + type_name(j));
      return;
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string q = at(p, it.key());
      if (it.key().empty()) {
        error(q, "expected a non-empty name");
        continue;
      }
      T v{};
      read_one(it.value(), q, v);
      out.emplace(it.key(), std::move(v));
    }
  }

  void scene(const json& j, Scene& s) {
    const std::string p;
    if (!j.is_object()) {
      error("", "expected a scene object at the top level, got " + type_name(j));
      return;
    }
    object(j, p,
           {"rasterproof", "name", "framebuffer", "viewport", "scissor", "camera", "lights", "materials", "textures",
            "samplers", "passes", "draws"});
    if (require(j, p, "rasterproof", "the format version, 1 (\"rasterproof\": 1)")) {
      std::uint64_t v = 0;
      if (uinteger(j["rasterproof"], "/rasterproof", 1, 1000, v) && v != kFormatVersion)
        error("/rasterproof", "unsupported format version " + std::to_string(v) + "; this build reads version 1");
    }
    opt(j, p, "name", [&](const json& v, const std::string& q) { string(v, q, s.name); });
    if (require(j, p, "framebuffer", "an object with at least width and height"))
      framebuffer(j["framebuffer"], "/framebuffer", s.framebuffer);
    view(j, p, s.framebuffer, s.viewport, s.scissor, s.camera);
    opt(j, p, "lights", [&](const json& v, const std::string& q) {
      if (!v.is_array()) {
        error(q, "expected an array of lights, got " + type_name(v));
        return;
      }
      if (v.size() > kMaxLights) {
        error(q, "too many lights (" + std::to_string(v.size()) + "); at most " + std::to_string(kMaxLights));
        return;
      }
      s.lights.resize(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) light(v[i], at(q, i), s.lights[i]);
    });
    opt(j, p, "materials", [&](const json& v, const std::string& q) {
      named_map(v, q, s.materials, [&](const json& x, const std::string& r, Material& m) { material(x, r, m); });
    });
    opt(j, p, "textures", [&](const json& v, const std::string& q) {
      named_map(v, q, s.textures, [&](const json& x, const std::string& r, Texture& t) { texture(x, r, t); });
    });
    opt(j, p, "samplers", [&](const json& v, const std::string& q) {
      named_map(v, q, s.samplers, [&](const json& x, const std::string& r, Sampler& m) { sampler(x, r, m); });
    });
    opt(j, p, "passes", [&](const json& v, const std::string& q) {
      if (!v.is_array()) {
        error(q, "expected an array of passes, got " + type_name(v));
        return;
      }
      if (v.size() > kMaxPasses) {
        error(q, "too many passes (" + std::to_string(v.size()) + "); at most " + std::to_string(kMaxPasses));
        return;
      }
      s.passes.resize(v.size());
      for (std::size_t i = 0; i < v.size() && errors.size() < kMaxDiagnostics; ++i) pass(v[i], at(q, i), s.passes[i]);
    });
    if (require(j, p, "draws", "an array of draws")) draw_list(j["draws"], "/draws", s.draws);
  }

  // The viewport, scissor and camera of a scene or a pass (`fb` its framebuffer).
  void view(const json& j, const std::string& p, const Framebuffer& fb, std::optional<Viewport>& vp_out,
            std::optional<Scissor>& sc_out, std::optional<Camera>& cam_out) {
    opt(j, p, "viewport", [&](const json& v, const std::string& q) {
      Viewport vp;
      viewport(v, q, vp, fb);
      vp_out = vp;
    });
    opt(j, p, "scissor", [&](const json& v, const std::string& q) {
      Scissor sc;
      scissor(v, q, sc, fb);
      sc_out = sc;
    });
    opt(j, p, "camera", [&](const json& v, const std::string& q) {
      Camera c;
      camera(v, q, c);
      cam_out = c;
    });
  }

  void draw_list(const json& d, const std::string& p, std::vector<Draw>& out) {
    if (!d.is_array()) {
      error(p, "expected an array of draws, got " + type_name(d));
    } else if (d.size() > kMaxDraws) {
      error(p, "too many draws (" + std::to_string(d.size()) + "); at most " + std::to_string(kMaxDraws));
    } else {
      out.resize(d.size());
      for (std::size_t i = 0; i < d.size() && errors.size() < kMaxDiagnostics; ++i) draw(d[i], at(p, i), out[i]);
    }
  }

  void pass(const json& j, const std::string& p, Pass& ps) {
    if (!object(j, p, {"name", "framebuffer", "viewport", "scissor", "camera", "draws"})) return;
    if (require(j, p, "name", "the pass's name (textures name it as their \"pass\")"))
      string(j["name"], at(p, "name"), ps.name);
    if (require(j, p, "framebuffer", "an object with at least width and height"))
      framebuffer(j["framebuffer"], at(p, "framebuffer"), ps.framebuffer);
    view(j, p, ps.framebuffer, ps.viewport, ps.scissor, ps.camera);
    if (require(j, p, "draws", "an array of draws")) draw_list(j["draws"], at(p, "draws"), ps.draws);
  }
};

// ---------------------------------------------------------------------------------------------
// Writer.
template <std::size_t N>
json vec_json(const std::array<float, N>& v) {
  json a = json::array();
  for (float f : v) a.push_back(float_to_json(f));
  return a;
}

json mat_json(const Mat4& m) {
  json a = json::array();
  for (const auto& r : m) a.push_back(vec_json(r));
  return a;
}

template <class E>
json enum_json(E e) {
  return std::string(to_string(e));
}

json texels_json(const std::vector<Vec4>& t) {
  json a = json::array();
  for (const auto& v : t) a.push_back(vec_json(v));
  return a;
}

json stencil_face_json(const StencilFace& f) {
  return {{"fail", enum_json(f.fail)},       {"pass", enum_json(f.pass)},      {"depth_fail", enum_json(f.depth_fail)},
          {"compare", enum_json(f.compare)}, {"compare_mask", f.compare_mask}, {"write_mask", f.write_mask},
          {"reference", f.reference}};
}

json blend_eq_json(const BlendEquation& e) {
  return {{"src", enum_json(e.src)}, {"dst", enum_json(e.dst)}, {"op", enum_json(e.op)}};
}

json state_json(const State& s) {
  json j = {{"cull", enum_json(s.cull)},
            {"front_face", enum_json(s.front_face)},
            {"polygon_mode", enum_json(s.polygon_mode)},
            {"provoking_vertex", enum_json(s.provoking_vertex)},
            {"interpolation", enum_json(s.interpolation)},
            {"line_width", float_to_json(s.line_width)},
            {"point_size", float_to_json(s.point_size)}};
  if (s.depth) {
    json d = {{"test", s.depth->test},
              {"write", s.depth->write},
              {"compare", enum_json(s.depth->compare)},
              {"clamp", s.depth->clamp}};
    if (s.depth->bias)
      d["bias"] = {{"constant", float_to_json(s.depth->bias->constant)},
                   {"slope", float_to_json(s.depth->bias->slope)},
                   {"clamp", float_to_json(s.depth->bias->clamp)}};
    j["depth"] = d;
  }
  if (s.stencil)
    j["stencil"] = {{"front", stencil_face_json(s.stencil->front)}, {"back", stencil_face_json(s.stencil->back)}};
  if (s.alpha_test)
    j["alpha_test"] = {{"compare", enum_json(s.alpha_test->compare)},
                       {"reference", float_to_json(s.alpha_test->reference)}};
  if (s.blend)
    j["blend"] = {{"color", blend_eq_json(s.blend->color)},
                  {"alpha", blend_eq_json(s.blend->alpha)},
                  {"constant", vec_json(s.blend->constant)}};
  std::string m;
  if (s.write_mask.r) m += 'r';
  if (s.write_mask.g) m += 'g';
  if (s.write_mask.b) m += 'b';
  if (s.write_mask.a) m += 'a';
  j["write_mask"] = m;
  return j;
}

json texture_json(const Texture& t) {
  json j = {{"format", enum_json(t.format)}};
  const bool sized_elsewhere =
      std::holds_alternative<TexelFile>(t.source) || std::holds_alternative<PassOutput>(t.source);
  if (!sized_elsewhere || t.width) j["width"] = t.width;
  if (!sized_elsewhere || t.height) j["height"] = t.height;
  std::visit(
      [&](const auto& src) {
        using T = std::decay_t<decltype(src)>;
        if constexpr (std::is_same_v<T, Checker>)
          j["generate"] = {{"checker", {{"size", src.size}, {"a", vec_json(src.a)}, {"b", vec_json(src.b)}}}};
        else if constexpr (std::is_same_v<T, Gradient>)
          j["generate"] = {
              {"gradient", {{"from", vec_json(src.from)}, {"to", vec_json(src.to)}, {"axis", enum_json(src.axis)}}}};
        else if constexpr (std::is_same_v<T, TexelIds>)
          j["generate"] = {{"texel_ids", json::object()}};
        else if constexpr (std::is_same_v<T, TexelData>)
          j["data"] = texels_json(src.texels);
        else if constexpr (std::is_same_v<T, TexelFile>)
          j["file"] = src.path;
        else {
          j["pass"] = src.pass;
          if (src.aspect != PassAspect::color) j["aspect"] = enum_json(src.aspect);
        }
      },
      t.source);
  if (t.mipmaps == MipmapSource::levels) {
    json l = json::array();
    for (const auto& lv : t.levels) l.push_back(texels_json(lv.texels));
    j["mipmaps"] = l;
  } else {
    j["mipmaps"] = enum_json(t.mipmaps);
  }
  return j;
}

}  // namespace

json float_to_json(float f) {
  if (std::isnan(f)) return "nan";
  if (std::isinf(f)) return f > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, f);
  const std::string s(buf, r.ptr);
  const double d = std::strtod(s.c_str(), nullptr);
  // The shortest float string read as a double must round back to the same float; if double
  // rounding could move it (a string within 2^-53 of a float midpoint), write the exact value.
  if (static_cast<float>(d) == f && std::signbit(d) == std::signbit(f)) return d;
  return static_cast<double>(f);
}

namespace {

json framebuffer_json(const Framebuffer& fb) {
  return {
      {"width", fb.width},
      {"height", fb.height},
      {"color", enum_json(fb.color)},
      {"depth", enum_json(fb.depth)},
      {"stencil", fb.stencil},
      {"samples", fb.samples},
      {"clear",
       {{"color", vec_json(fb.clear.color)}, {"depth", float_to_json(fb.clear.depth)}, {"stencil", fb.clear.stencil}}}};
}

// A scene's or a pass's viewport, scissor and camera, where given.
void view_json(const std::optional<Viewport>& viewport, const std::optional<Scissor>& scissor,
               const std::optional<Camera>& camera, json& j) {
  if (viewport) {
    const Viewport& v = *viewport;
    j["viewport"] = {{"x", float_to_json(v.x)},
                     {"y", float_to_json(v.y)},
                     {"width", float_to_json(v.width)},
                     {"height", float_to_json(v.height)},
                     {"min_depth", float_to_json(v.min_depth)},
                     {"max_depth", float_to_json(v.max_depth)}};
  }
  if (scissor)
    j["scissor"] = {{"x", scissor->x}, {"y", scissor->y}, {"width", scissor->width}, {"height", scissor->height}};
  if (camera) {
    json c;
    if (const auto* la = std::get_if<LookAt>(&camera->view))
      c["view"] = {{"eye", vec_json(la->eye)}, {"target", vec_json(la->target)}, {"up", vec_json(la->up)}};
    else
      c["view"] = {{"matrix", mat_json(std::get<Mat4>(camera->view))}};
    if (const auto* p = std::get_if<Perspective>(&camera->projection))
      c["projection"] = {{"perspective",
                          {{"fovy_deg", float_to_json(p->fovy_deg)},
                           {"aspect", float_to_json(p->aspect)},
                           {"near", float_to_json(p->near)},
                           {"far", float_to_json(p->far)}}}};
    else if (const auto* o = std::get_if<Ortho>(&camera->projection))
      c["projection"] = {{"ortho",
                          {{"left", float_to_json(o->left)},
                           {"right", float_to_json(o->right)},
                           {"bottom", float_to_json(o->bottom)},
                           {"top", float_to_json(o->top)},
                           {"near", float_to_json(o->near)},
                           {"far", float_to_json(o->far)}}}};
    else
      c["projection"] = {{"matrix", mat_json(std::get<Mat4>(camera->projection))}};
    j["camera"] = c;
  }
}

json draw_json(const Draw& d) {
  json o = {{"topology", enum_json(d.topology)}, {"space", enum_json(d.space)}};
  if (d.model) o["model"] = mat_json(*d.model);
  json v;
  json pos = json::array();
  for (const auto& p : d.vertices.position) pos.push_back(vec_json(p));
  v["position"] = pos;
  auto attr = [&](const char* key, const auto& arr) {
    if (arr.empty()) return;
    json a = json::array();
    for (const auto& e : arr) a.push_back(vec_json(e));
    v[key] = a;
  };
  attr("color", d.vertices.color);
  attr("normal", d.vertices.normal);
  attr("uv", d.vertices.uv);
  attr("world_position", d.vertices.world_position);
  attr("tangent", d.vertices.tangent);
  o["vertices"] = v;
  if (d.indices) o["indices"] = *d.indices;
  o["state"] = state_json(d.state);
  if (d.shading)
    o["shading"] = {{"model", enum_json(d.shading->model)},
                    {"reflection", enum_json(d.shading->reflection)},
                    {"material", d.shading->material},
                    {"normals", enum_json(d.shading->normals)}};
  if (d.texture)
    o["texture"] = {{"texture", d.texture->texture},
                    {"sampler", d.texture->sampler},
                    {"function", enum_json(d.texture->function)},
                    {"projector",
                     {{"type", enum_json(d.texture->projector.type)},
                      {"input", enum_json(d.texture->projector.input)},
                      {"axis", enum_json(d.texture->projector.axis)}}}};
  const auto height_map_json = [](const HeightMap& m) -> json {
    return {{"texture", m.texture}, {"sampler", m.sampler}, {"scale", float_to_json(m.scale)}};
  };
  if (d.displacement) o["displacement"] = height_map_json(*d.displacement);
  if (d.bump) o["bump"] = height_map_json(*d.bump);
  if (d.shadow) {
    json& sh = o["shadow"] = {{"texture", d.shadow->texture},
                              {"sampler", d.shadow->sampler},
                              {"light", d.shadow->light},
                              {"bias", float_to_json(d.shadow->bias)}};
    if (d.shadow->matrix) sh["matrix"] = mat_json(*d.shadow->matrix);
  }
  return o;
}

json pass_json(const Pass& ps) {
  json j = {{"name", ps.name}, {"framebuffer", framebuffer_json(ps.framebuffer)}};
  view_json(ps.viewport, ps.scissor, ps.camera, j);
  json draws = json::array();
  for (const Draw& d : ps.draws) draws.push_back(draw_json(d));
  j["draws"] = draws;
  return j;
}

}  // namespace

json to_json(const Scene& s) {
  json j;
  j["rasterproof"] = kFormatVersion;
  if (!s.name.empty()) j["name"] = s.name;
  j["framebuffer"] = framebuffer_json(s.framebuffer);
  view_json(s.viewport, s.scissor, s.camera, j);
  if (!s.lights.empty()) {
    json a = json::array();
    for (const Light& l : s.lights) {
      json o = {{"type", enum_json(l.type)}, {"color", vec_json(l.color)}};
      if (l.type == LightType::point || l.type == LightType::spot) o["position"] = vec_json(l.position);
      if (l.type == LightType::directional || l.type == LightType::spot) o["direction"] = vec_json(l.direction);
      if (l.type == LightType::point || l.type == LightType::spot)
        if (l.attenuation) o["attenuation"] = vec_json(*l.attenuation);
      if (l.type == LightType::spot) {
        o["exponent"] = float_to_json(l.exponent);
        o["cutoff_deg"] = float_to_json(l.cutoff_deg);
      }
      a.push_back(o);
    }
    j["lights"] = a;
  }
  if (!s.materials.empty()) {
    json m = json::object();
    for (const auto& [k, v] : s.materials)
      m[k] = {{"ambient", vec_json(v.ambient)},
              {"diffuse", vec_json(v.diffuse)},
              {"specular", vec_json(v.specular)},
              {"shininess", float_to_json(v.shininess)},
              {"alpha", float_to_json(v.alpha)}};
    j["materials"] = m;
  }
  if (!s.textures.empty()) {
    json t = json::object();
    for (const auto& [k, v] : s.textures) t[k] = texture_json(v);
    j["textures"] = t;
  }
  if (!s.samplers.empty()) {
    json t = json::object();
    for (const auto& [k, v] : s.samplers)
      t[k] = {{"address", {enum_json(v.address[0]), enum_json(v.address[1])}},
              {"border", vec_json(v.border)},
              {"mag", enum_json(v.mag)},
              {"min", enum_json(v.min)},
              {"mip", enum_json(v.mip)},
              {"lod_bias", float_to_json(v.lod_bias)},
              {"min_lod", float_to_json(v.min_lod)},
              {"max_lod", float_to_json(v.max_lod)},
              {"anisotropy", float_to_json(v.anisotropy)}};
    j["samplers"] = t;
  }
  if (!s.passes.empty()) {
    json a = json::array();
    for (const Pass& ps : s.passes) a.push_back(pass_json(ps));
    j["passes"] = a;
  }
  json draws = json::array();
  for (const Draw& d : s.draws) draws.push_back(draw_json(d));
  j["draws"] = draws;
  return j;
}

std::string to_json_string(const Scene& s, int indent) { return to_json(s).dump(indent) + "\n"; }

void save_scene_file(const Scene& s, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << to_json_string(s);
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

LoadResult parse_scene(std::string_view text, const std::filesystem::path& base_dir) {
  LoadResult r;
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    r.errors.push_back({"", "empty input; expected a JSON scene object"});
    return r;
  }
  if (text.size() > kMaxSceneBytes) {
    r.errors.push_back(
        {"", "scene text is " + std::to_string(text.size()) + " bytes; at most " + std::to_string(kMaxSceneBytes)});
    return r;
  }
  if (text.size() > limits().scene_bytes) {
    r.errors.push_back({"", "scene text of " + std::to_string(text.size()) +
                                " bytes is over the limit scene-bytes = " + std::to_string(limits().scene_bytes) +
                                " (raise it with --limit scene-bytes=N; docs/scene-format.md, Limits)"});
    return r;
  }
  const DepthScan ds = scan_depth(text);
  if (ds.too_deep_at != std::string_view::npos) {
    r.errors.push_back({"", "nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels at " +
                                line_col(text, ds.too_deep_at) + "; a scene needs at most 6"});
    return r;
  }
  json j;
  PointerSax sax(j);
  json::sax_parse(text.begin(), text.end(), &sax);
  if (sax.failed) {
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: ...";
    // keep what follows the position (ours is given once, below).
    std::string what = sax.error_what;
    const bool overflow = what.find("out_of_range.406") != std::string::npos;
    if (auto k = what.find("column "); k != std::string::npos) {
      if (auto k2 = what.find(": ", k); k2 != std::string::npos) what = what.substr(k2 + 2);
    } else if (auto k3 = what.find("] "); k3 != std::string::npos) {
      what = what.substr(k3 + 2);
    }
    const std::size_t at = sax.error_byte ? sax.error_byte - 1 : 0;
    if (overflow) {
      // A number beyond double's range (nlohmann: "number overflow parsing '1e400'").
      r.errors.push_back({sax.error_pointer, "not a usable JSON number at " + line_col(text, at) + ": " + what +
                                                 " (numbers must fit a double)"});
    } else {
      const bool truncated = sax.error_byte >= text.size();
      r.errors.push_back({sax.error_pointer, std::string("not valid JSON") + (truncated ? " (truncated?)" : "") +
                                                 " at " + line_col(text, at) + ": " + what});
    }
    return r;
  }
  if (!sax.duplicate.empty()) {
    r.errors.push_back({sax.duplicate, "the key appears twice in its object (a key may appear once)"});
    return r;
  }
  Reader rd;
  Scene s;
  rd.scene(j, s);
  r.errors = std::move(rd.errors);
  s.base_dir = base_dir.string();
  // Pass textures without a declared size take their pass's framebuffer's.
  for (auto& [name, t] : s.textures)
    if (const auto* po = std::get_if<PassOutput>(&t.source))
      for (const Pass& ps : s.passes)
        if (ps.name == po->pass) {
          if (!t.width) t.width = ps.framebuffer.width;
          if (!t.height) t.height = ps.framebuffer.height;
        }
  // File textures without a declared size take the file's.
  for (auto& [name, t] : s.textures) {
    const auto* f = std::get_if<TexelFile>(&t.source);
    if (!f || f->path.empty() || (t.width && t.height)) continue;
    try {
      auto [w, h] = image::probe_size(std::filesystem::path(s.base_dir) / f->path);
      if (!t.width) t.width = w;
      if (!t.height) t.height = h;
    } catch (const image::ImageError& e) {
      r.errors.push_back({"/textures/" + name + "/file", e.what()});
    }
  }
  if (r.errors.empty()) {
    auto more = validate(s, base_dir);
    r.errors.insert(r.errors.end(), more.begin(), more.end());
  }
  if (r.errors.empty()) r.errors = check_limits(s);  // before anything is allocated for it
  // A texture file is decoded once here: a truncated or corrupt image is bad input, found by
  // validate, not a target error later.
  for (const auto& [name, t] : s.textures) {
    const auto* f = std::get_if<TexelFile>(&t.source);
    if (!f || f->path.empty() || !r.errors.empty()) continue;
    try {
      image::read_rgba(std::filesystem::path(s.base_dir) / f->path, std::pair{t.width, t.height});
    } catch (const image::ImageError& e) {
      r.errors.push_back({"/textures/" + name + "/file", e.what()});
    }
  }
  if (r.errors.empty()) r.scene = std::move(s);
  return r;
}

LoadResult load_scene_file(const std::filesystem::path& path) {
  LoadResult r;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    r.errors.push_back({"", "no such file"});
    return r;
  }
  if (std::filesystem::is_directory(path, ec)) {
    r.errors.push_back({"", "is a directory, expected a scene file"});
    return r;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxSceneBytes) {
    r.errors.push_back(
        {"", "file is " + std::to_string(size) + " bytes; a scene is at most " + std::to_string(kMaxSceneBytes)});
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.errors.push_back({"", "cannot open for reading"});
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path.parent_path());
}

}  // namespace rasterproof::scene
