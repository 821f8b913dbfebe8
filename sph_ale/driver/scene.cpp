// Scene reader: toml++ parses, the schema table (scene_schema.cpp) checks every key and
// writes it into SimConfig, and the checks that involve several keys follow.
#include "scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include "scene_schema.hpp"
#include "sph_ale/stl_reader.hpp"

namespace sph_ale::scene {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAxis[3] = {"x", "y", "z"};

// ---- text helpers ---------------------------------------------------------------------

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  std::string s = os.str();
  if (std::isfinite(v) && s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += c == '\n' ? "\\n" : c == '\t' ? "\\t" : "?";
    } else {
      out += c;
    }
  }
  return out + '"';
}

std::string kind_of(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

// The value written inline, as TOML would show it.
std::string render(const toml::node& n) {
  if (auto s = n.as_string()) return quote(s->get());
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (auto f = n.as_floating_point()) {
    const double v = f->get();
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return number_text(v);
  }
  if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
  if (auto a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + render(*a->get(i));
    return out + "]";
  }
  if (auto t = n.as_table()) {
    std::string out = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      out += (first ? " " : ", ") + std::string(k.str()) + " = " + render(v);
      first = false;
    }
    return out + (first ? "}" : " }");
  }
  std::ostringstream os;
  if (auto d = n.as_date()) os << *d;
  else if (auto tm = n.as_time()) os << *tm;
  else if (auto dt = n.as_date_time()) os << *dt;
  return os.str();
}

// "string \"abc\"", "integer 3", "array [1, 2]": what a value is, for error messages.
std::string describe(const toml::node& n) {
  std::string text = render(n);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return kind_of(n) + " " + text;
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

bool close_enough(std::string_view typed, std::string_view candidate, std::size_t d) {
  return d <= std::max<std::size_t>(1, std::min(typed.size(), candidate.size()) / 3);
}

std::string section_title(const SectionSpec& s) {
  return s.array ? "[[" + std::string(s.name) + "]]" : "[" + std::string(s.name) + "]";
}

bool contains(const std::vector<std::string_view>& v, std::string_view x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

// ---- the reader -----------------------------------------------------------------------

class Reader {
 public:
  Reader(std::string source, std::string base_dir)
      : source_(std::move(source)), base_dir_(base_dir.empty() ? "." : base_dir) {}

  void apply_override(toml::table& doc, const std::string& text);
  Scene build(const toml::table& doc);

 private:
  std::string source_;
  fs::path base_dir_;
  int dim_ = 2;
  std::map<std::string, std::string> override_of_;    // display key -> override text
  std::map<std::string, const toml::node*> node_of_;  // display key -> node in the scene

  // ---- errors ----
  std::string where(std::string key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw SceneError(one_line(where(key) + msg));
  }
  [[noreturn]] void bad(const std::string& key, const std::string& msg) const {
    fail(key, key + ": " + msg);
  }
  [[noreturn]] void bad_override(const std::string& text, const std::string& msg) const {
    throw SceneError(one_line(source_ + ": override '" + text + "': " + msg));
  }
  std::string suggestion(std::string_view section, const std::string& prefix,
                         std::string_view name) const;

  // ---- keys ----
  void process_table(const SectionSpec& sec, const toml::table& tbl, const std::string& prefix,
                     std::size_t index, Scene& cfg);
  void apply_key(const KeySpec& spec, const toml::node& node, const std::string& key,
                 std::size_t index, Scene& cfg);
  Value convert(const KeySpec& spec, const toml::node& node, const std::string& key) const;
  double number(const toml::node& node, const std::string& key, const std::string& what) const;
  Vec3 vector(const toml::node& node, const std::string& key) const;
  void check_range(const KeySpec& spec, double v, const std::string& key) const;
  void check_choice(const KeySpec& spec, const std::string& s, const std::string& key) const;

  // ---- checks across keys ----
  void validate(Scene& cfg);
  void check_inside_domain(const SimConfig& cfg, const Vec3& lo, const Vec3& hi,
                           const std::string& what, const std::string& key_lo,
                           const std::string& key_hi) const;
  void check_box(const Vec3& lo, const Vec3& hi, const std::string& prefix) const;
};

// "scene.toml:12:5: " from the innermost enclosing key that has a location, or
// "scene.toml: override 'k=v': " when that key was set by an override.
std::string Reader::where(std::string key) const {
  while (true) {
    if (auto o = override_of_.find(key); o != override_of_.end())
      return source_ + ": override '" + o->second + "': ";
    if (auto n = node_of_.find(key); n != node_of_.end() && n->second->source().begin.line > 0) {
      const auto& b = n->second->source().begin;
      return source_ + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": ";
    }
    if (key.empty()) return source_ + ": ";
    // strip the last component: "wall[0].points[2]" -> "wall[0].points" -> "wall[0]" -> "wall"
    const auto cut = key.find_last_of(".[");
    key = cut == std::string::npos ? std::string() : key.substr(0, cut);
  }
}

// " (did you mean 'numerics.dx'?)" or "".
std::string Reader::suggestion(std::string_view section, const std::string& prefix,
                               std::string_view name) const {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  auto consider = [&](std::string_view candidate, std::string shown) {
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_d && close_enough(name, candidate, d)) {
      best_d = d;
      best = std::move(shown);
    }
  };
  for (const KeySpec& k : keys())
    if (k.section() == section)
      consider(k.key(), prefix.empty() ? std::string(k.key()) : prefix + "." + std::string(k.key()));
  if (section.empty())
    for (const SectionSpec& s : sections())
      if (!s.name.empty()) consider(s.name, section_title(s));
  if (best.empty())  // the right key in the wrong section?
    for (const KeySpec& k : keys())
      if (k.key() == name && k.section() != section) {
        best = std::string(k.path);
        break;
      }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

void Reader::apply_override(toml::table& doc, const std::string& text) {
  const auto eq = text.find('=');
  const std::string path = eq == std::string::npos ? std::string() : trim(text.substr(0, eq));
  if (path.empty())
    bad_override(text, "expected KEY=VALUE, e.g. numerics.dx=0.01 or wall.0.velocity=[1,0]");
  const std::string value_text = trim(text.substr(eq + 1));

  // "wall[0].velocity" and "wall.0.velocity" are the same key.
  std::vector<std::string> parts;
  {
    std::string p = path;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p[i] == '[' || p[i] == ']') {
        p[i] = p[i] == '[' ? '.' : ' ';
      }
    p.erase(std::remove(p.begin(), p.end(), ' '), p.end());
    std::size_t start = 0;
    while (true) {
      const auto dot = p.find('.', start);
      parts.push_back(p.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }
  for (const std::string& part : parts)
    if (part.empty()) bad_override(text, "malformed key '" + path + "'; expected e.g. numerics.dx");

  const SectionSpec* sec = nullptr;
  std::size_t index = 0;
  std::string key_name, display;
  auto unknown = [&](const std::string& shown, std::string_view section, const std::string& prefix,
                     std::string_view name) {
    throw SceneError(one_line(source_ + ": override '" + text + "': unknown key '" + shown + "'" +
                              suggestion(section, prefix, name)));
  };
  if (parts.size() == 1) {
    key_name = parts[0];
    if (const SectionSpec* s = find_section(key_name); s && !s->name.empty())
      bad_override(text, "'" + key_name + "' is a section; name one of its keys, e.g. " +
                             key_name + (s->array ? ".0." : ".") + "KEY=VALUE");
    sec = find_section("");
    display = key_name;
  } else {
    sec = find_section(parts[0]);
    if (!sec || sec->name.empty()) {
      // Suggest the nearest section with the rest of the key: numeric.dx -> numerics.dx.
      std::string hint;
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (const SectionSpec& s : sections()) {
        const std::size_t d = edit_distance(parts[0], s.name);
        if (!s.name.empty() && d < best && close_enough(parts[0], s.name, d)) {
          best = d;
          hint = std::string(s.name) + path.substr(parts[0].size());
        }
      }
      throw SceneError(one_line(source_ + ": override '" + text + "': unknown key '" + path + "'" +
                                (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)")));
    }
    if (sec->array) {
      if (parts.size() != 3 || parts[1].find_first_not_of("0123456789") != std::string::npos ||
          parts[1].size() > 9)
        bad_override(text, "'" + parts[0] + "' holds " + section_title(*sec) +
                               " entries: select one by index, e.g. " + parts[0] + ".0." +
                               parts.back() + "=VALUE");
      index = std::stoul(parts[1]);
      key_name = parts[2];
      display = parts[0] + "[" + parts[1] + "]." + key_name;
    } else {
      if (parts.size() != 2) unknown(path, sec->name, parts[0], parts[1]);
      key_name = parts[1];
      display = parts[0] + "." + key_name;
    }
  }
  const KeySpec* spec = find_key(sec->name, key_name);
  if (!spec) {
    const std::string prefix = display.substr(0, display.size() - key_name.size() -
                                                     (display.size() > key_name.size() ? 1 : 0));
    unknown(display, sec->name, prefix, key_name);
  }

  // The value, in TOML syntax; a string key also takes a bare word.
  toml::table parsed;
  try {
    const std::string doc_text = "v = " + value_text;
    parsed = toml::parse(std::string_view(doc_text), std::string_view("override"));
    if (parsed.size() != 1) bad_override(text, "the value '" + value_text + "' is not one TOML value");
  } catch (const toml::parse_error& e) {
    if (spec->type != ValueType::String || value_text.empty())
      bad_override(text, "the value '" + value_text + "' is not a TOML value (" +
                             std::string(e.description()) + ")");
    parsed.clear();
    parsed.insert("v", value_text);  // a bare word for a string key: numerics.limiter=minmod
  }
  const toml::node& value = *parsed.get("v");

  toml::table* target = &doc;
  if (!sec->name.empty()) {
    const std::string name(sec->name);
    if (!doc.contains(name)) {
      if (sec->array) doc.insert(name, toml::array{});
      else doc.insert(name, toml::table{});
    }
    toml::node* node = doc.get(name);
    if (sec->array) {
      toml::array* arr = node->as_array();
      if (!arr) bad_override(text, "'" + name + "' in the scene is not an array of tables " + section_title(*sec));
      if (index > arr->size())
        bad_override(text, "the scene has " + std::to_string(arr->size()) + " " +
                               section_title(*sec) + " entries; index " +
                               std::to_string(arr->size()) + " adds one, " +
                               std::to_string(index) + " is out of range");
      if (index == arr->size()) arr->push_back(toml::table{});
      target = arr->get(index)->as_table();
      if (!target) bad_override(text, name + "[" + std::to_string(index) + "] in the scene is not a table");
    } else {
      target = node->as_table();
      if (!target) bad_override(text, "'" + name + "' in the scene is not a table " + section_title(*sec));
    }
  }
  target->insert_or_assign(key_name, value);
  override_of_[display] = text;
}

Scene Reader::build(const toml::table& doc) {
  Scene cfg;

  // Top-level names: sections of the right kind, or top-level keys.
  for (auto&& [k, node] : doc) {
    const std::string name(k.str());
    node_of_[name] = &node;
    const SectionSpec* sec = find_section(name);
    if (sec && !sec->name.empty()) {
      const toml::array* arr = node.as_array();
      if (sec->array && !(arr && (arr->empty() || arr->is_array_of_tables())))
        bad(name, "expected " + section_title(*sec) + " entries (an array of tables), got " +
                      describe(node));
      if (!sec->array && !node.is_table())
        bad(name, "expected a table " + section_title(*sec) + ", got " + describe(node));
    } else if (!find_key("", name)) {
      fail(name, "unknown key '" + name + "'" + suggestion("", "", name));
    }
  }

  for (const SectionSpec& sec : sections()) {
    const std::string name(sec.name);
    if (sec.name.empty()) {
      process_table(sec, doc, "", 0, cfg);
      dim_ = cfg.dimension;
      continue;
    }
    const toml::node* node = doc.get(name);
    if (!sec.array) {
      static const toml::table empty;
      process_table(sec, node ? *node->as_table() : empty, name, 0, cfg);
      continue;
    }
    const toml::array* arr = node ? node->as_array() : nullptr;
    const std::size_t n = arr ? arr->size() : 0;
    if (n < sec.min_entries)
      fail(name, "at least " + std::to_string(sec.min_entries) + " " + section_title(sec) +
                     " entr" + (sec.min_entries == 1 ? "y is" : "ies are") + " required, found " +
                     std::to_string(n));
    sec.resize(cfg, n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string prefix = name + "[" + std::to_string(i) + "]";
      node_of_[prefix] = arr->get(i);
      process_table(sec, *arr->get(i)->as_table(), prefix, i, cfg);
    }
  }

  validate(cfg);
  return cfg;
}

void Reader::process_table(const SectionSpec& sec, const toml::table& tbl,
                           const std::string& prefix, std::size_t index, Scene& cfg) {
  auto display = [&](std::string_view key) {
    return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
  };
  const bool top = sec.name.empty();
  const std::string missing_section =
      (!top && !node_of_.count(prefix)) ? " (the scene has no " + section_title(sec) + ")" : "";

  // Keys that others depend on come first: the dimension (vector lengths) and the
  // discriminator of the section (which keys apply).
  std::vector<std::string_view> first;
  if (top) first.push_back("dimension");
  if (!sec.discriminator.empty()) first.push_back(sec.discriminator);
  std::string variant;
  for (const std::string_view k : first) {
    const KeySpec* spec = find_key(sec.name, k);
    if (!spec) continue;  // a section whose discriminator has no key row: nothing to read
    const std::string key = display(k);
    if (const toml::node* node = tbl.get(k)) {
      node_of_[key] = node;
      apply_key(*spec, *node, key, index, cfg);
      if (k == sec.discriminator) variant = node->value_or(std::string());
    } else if (spec->required) {
      fail(prefix, key + ": required key is missing" + missing_section);
    }
    if (top) dim_ = cfg.dimension;
  }

  // Unknown keys and keys of another variant first, then the values in schema order (so
  // errors come in the order of the documentation, not toml++'s alphabetical order).
  for (auto&& [k, node] : tbl) {
    const std::string name(k.str());
    if (top && !name.empty() && find_section(name)) continue;
    if (contains(first, name)) continue;
    const std::string key = display(name);
    node_of_[key] = &node;
    const KeySpec* spec = find_key(sec.name, name);
    if (!spec) fail(key, "unknown key '" + key + "'" + suggestion(sec.name, prefix, name));
    if (!spec->variants.empty() && !contains(spec->variants, variant)) {
      std::string list;
      for (std::size_t i = 0; i < spec->variants.size(); ++i)
        list += (i ? " or " : "") + quote(spec->variants[i]);
      bad(key, "applies only to " + std::string(sec.discriminator) + " = " + list + ", not to " +
                   std::string(sec.discriminator) + " = " + quote(variant));
    }
  }
  for (const KeySpec& spec : keys()) {
    if (spec.section() != sec.name || contains(first, spec.key())) continue;
    if (const toml::node* node = tbl.get(spec.key()))
      apply_key(spec, *node, display(spec.key()), index, cfg);
  }

  for (const KeySpec& spec : keys()) {
    if (spec.section() != sec.name || !spec.required || contains(first, spec.key())) continue;
    if (!spec.variants.empty() && !contains(spec.variants, variant)) continue;
    if (tbl.contains(spec.key())) continue;
    std::string why = ": required key is missing";
    if (!spec.variants.empty())
      why += " (needed for " + std::string(sec.discriminator) + " = " + quote(variant) + ")";
    fail(prefix, display(spec.key()) + why + missing_section);
  }
}

void Reader::apply_key(const KeySpec& spec, const toml::node& node, const std::string& key,
                       std::size_t index, Scene& cfg) {
  const Value v = convert(spec, node, key);
  Target t{cfg, index};
  spec.set(t, v);
}

double Reader::number(const toml::node& node, const std::string& key,
                      const std::string& what) const {
  double v = 0.0;
  if (auto i = node.as_integer()) v = static_cast<double>(i->get());
  else if (auto f = node.as_floating_point()) v = f->get();
  else bad(key, "expected " + what + ", got " + describe(node));
  if (!std::isfinite(v)) bad(key, "expected a finite number, got " + render(node));
  return v;
}

Vec3 Reader::vector(const toml::node& node, const std::string& key) const {
  const std::string want = "a vector of " + std::to_string(dim_) + " numbers (dimension = " +
                           std::to_string(dim_) + ")";
  const toml::array* arr = node.as_array();
  if (!arr) bad(key, "expected " + want + ", got " + describe(node));
  if (arr->size() != static_cast<std::size_t>(dim_))
    bad(key, "expected " + want + ", got " + std::to_string(arr->size()) + " component" +
                 (arr->size() == 1 ? "" : "s") + ": " + render(node));
  Vec3 out = Vec3::Zero();
  for (int d = 0; d < dim_; ++d) {
    const toml::node& c = *arr->get(static_cast<std::size_t>(d));
    if (!c.is_number()) bad(key, "component " + std::to_string(d) + " is " + describe(c) + ", expected a number");
    out[d] = number(c, key, "a number");
  }
  return out;
}

void Reader::check_range(const KeySpec& spec, double v, const std::string& key) const {
  const bool low = spec.min && (spec.min_exclusive ? !(v > *spec.min) : !(v >= *spec.min));
  const bool high = spec.max && (spec.max_exclusive ? !(v < *spec.max) : !(v <= *spec.max));
  if (low || high) {
    const std::string shown = spec.type == ValueType::Integer
                                  ? std::to_string(static_cast<long long>(v))
                                  : number_text(v);
    bad(key, "must be " + constraint_text(spec) + ", got " + shown);
  }
}

void Reader::check_choice(const KeySpec& spec, const std::string& s, const std::string& key) const {
  if (spec.choices.empty() || contains(spec.choices, s)) return;
  std::string hint;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (std::string_view c : spec.choices) {
    const std::size_t d = edit_distance(s, c);
    if (d < best && close_enough(s, c, d)) {
      best = d;
      hint = "; did you mean " + quote(c) + "?";
    }
  }
  bad(key, "unknown value " + quote(s) + " (" + constraint_text(spec) + ")" + hint);
}

Value Reader::convert(const KeySpec& spec, const toml::node& node, const std::string& key) const {
  Value v;
  v.type = spec.type;
  switch (spec.type) {
    case ValueType::Integer: {
      if (auto i = node.as_integer()) {
        v.integer = i->get();
      } else if (auto f = node.as_floating_point();
                 f && std::isfinite(f->get()) && std::floor(f->get()) == f->get() &&
                 std::abs(f->get()) < 1e15) {
        v.integer = static_cast<long long>(f->get());
      } else {
        bad(key, "expected an integer, got " + describe(node));
      }
      if (std::abs(v.integer) > std::numeric_limits<int>::max())
        bad(key, "integer " + std::to_string(v.integer) + " is out of range");
      check_range(spec, static_cast<double>(v.integer), key);
      break;
    }
    case ValueType::Number:
      v.number = number(node, key, "a number");
      check_range(spec, v.number, key);
      break;
    case ValueType::Boolean:
      if (auto b = node.as_boolean()) v.boolean = b->get();
      else bad(key, "expected true or false, got " + describe(node));
      break;
    case ValueType::String:
      if (auto s = node.as_string()) v.string = s->get();
      else bad(key, "expected a string, got " + describe(node));
      check_choice(spec, v.string, key);
      break;
    case ValueType::Vector:
      v.vector = vector(node, key);
      break;
    case ValueType::StringList: {
      const toml::array* arr = node.as_array();
      if (!arr) bad(key, "expected a list of strings, got " + describe(node));
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::node& e = *arr->get(i);
        if (!e.is_string())
          bad(key, "element " + std::to_string(i) + " is " + describe(e) + ", expected a string");
        v.strings.push_back(e.as_string()->get());
        check_choice(spec, v.strings.back(), key);
      }
      break;
    }
    case ValueType::PointList: {
      const toml::array* arr = node.as_array();
      if (!arr) bad(key, "expected a list of points [[x, y], ...], got " + describe(node));
      for (std::size_t i = 0; i < arr->size(); ++i)
        v.points.push_back(vector(*arr->get(i), key + "[" + std::to_string(i) + "]"));
      break;
    }
  }
  return v;
}

void Reader::check_box(const Vec3& lo, const Vec3& hi, const std::string& prefix) const {
  for (int d = 0; d < dim_; ++d)
    if (!(hi[d] > lo[d]))
      bad(prefix + ".max", "max." + std::string(kAxis[d]) + " = " + number_text(hi[d]) +
                               " must be greater than min." + kAxis[d] + " = " + number_text(lo[d]));
}

void Reader::check_inside_domain(const SimConfig& cfg, const Vec3& lo, const Vec3& hi,
                                 const std::string& what, const std::string& key_lo,
                                 const std::string& key_hi) const {
  for (int d = 0; d < dim_; ++d) {
    const std::string ax = kAxis[d];
    if (lo[d] < cfg.domain_min[d])
      fail(key_lo, what + " extends outside the domain: " + key_lo + "." + ax + " = " +
                       number_text(lo[d]) + " < domain.min." + ax + " = " +
                       number_text(cfg.domain_min[d]));
    if (hi[d] > cfg.domain_max[d])
      fail(key_hi, what + " extends outside the domain: " + key_hi + "." + ax + " = " +
                       number_text(hi[d]) + " > domain.max." + ax + " = " +
                       number_text(cfg.domain_max[d]));
  }
}

void Reader::validate(Scene& cfg) {
  check_box(cfg.domain_min, cfg.domain_max, "domain");
  if (dim_ == 3 && !node_of_.count("fluid.gravity") && !override_of_.count("fluid.gravity"))
    cfg.gravity = Vec3(0.0, 0.0, -9.81);

  for (std::size_t i = 0; i < cfg.blocks.size(); ++i) {
    const FluidBlockSpec& b = cfg.blocks[i];
    const std::string p = "fluid_block[" + std::to_string(i) + "]";
    check_box(b.min, b.max, p);
    check_inside_domain(cfg, b.min, b.max, p, p + ".min", p + ".max");
    for (int d = 0; d < dim_; ++d)
      if (b.max[d] - b.min[d] < cfg.dx)
        fail(p, p + " is thinner than numerics.dx along " + kAxis[d] + " (" +
                    number_text(b.max[d] - b.min[d]) + " m < " + number_text(cfg.dx) +
                    " m) and would hold no particles");
    for (std::size_t j = 0; j < i; ++j) {
      const FluidBlockSpec& o = cfg.blocks[j];
      bool overlap = true;
      for (int d = 0; d < dim_; ++d)
        overlap = overlap && std::min(b.max[d], o.max[d]) > std::max(b.min[d], o.min[d]);
      if (overlap)
        fail(p, p + " overlaps fluid_block[" + std::to_string(j) +
                    "]; particles would be placed twice");
    }
  }

  std::map<std::string, std::size_t> wall_names;
  for (std::size_t i = 0; i < cfg.walls.size(); ++i) {
    WallSpec& w = cfg.walls[i];
    const std::string p = "wall[" + std::to_string(i) + "]";
    if (!node_of_.count(p + ".name") && !override_of_.count(p + ".name"))
      w.name = "wall" + std::to_string(i);
    if (!valid_name(w.name))
      bad(p + ".name", "invalid name " + quote(w.name) +
                           " (use letters, digits, '_', '-' and '.')");
    if (auto [it, fresh] = wall_names.emplace(w.name, i); !fresh)
      bad(p + ".name", "duplicate wall name " + quote(w.name) + " (also the name of wall[" +
                           std::to_string(it->second) + "])");
    if (w.open_faces.empty()) w.open_faces.assign(6, false);

    switch (w.kind) {
      case WallSpec::Kind::Box:
        check_box(w.min, w.max, p);
        if (dim_ == 2 && (w.open_faces[4] || w.open_faces[5]))
          bad(p + ".open_faces", "faces \"-z\" and \"+z\" do not exist in 2D");
        break;
      case WallSpec::Kind::Polygon: {
        if (dim_ != 2)
          bad(p + ".type", "\"polygon\" walls are 2D only (dimension = 3); use \"stl\" or \"box\"");
        const std::size_t n = w.points.size();
        if (n < 3)
          bad(p + ".points", "a polygon needs at least 3 points, got " + std::to_string(n));
        double area2 = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
          const Vec3& a = w.points[k];
          const Vec3& b = w.points[(k + 1) % n];
          if (a == b)
            bad(p + ".points",
                "point " + std::to_string((k + 1) % n) + " repeats point " + std::to_string(k) +
                    (k + 1 == n ? " (the polygon closes by itself: do not repeat the first point)"
                                : ""));
          area2 += a.x() * b.y() - b.x() * a.y();
        }
        if (std::abs(area2) <= 1e-12 * std::pow((cfg.domain_max - cfg.domain_min).norm(), 2))
          bad(p + ".points", "the polygon has zero area");
        break;
      }
      case WallSpec::Kind::Stl: {
        if (dim_ != 3)
          bad(p + ".type", "\"stl\" walls are 3D only (dimension = 2); use \"polygon\" or \"box\"");
        const fs::path given(w.file);
        const fs::path resolved =
            fs::absolute(given.is_absolute() ? given : base_dir_ / given).lexically_normal();
        std::error_code ec;
        if (!fs::exists(resolved, ec))
          bad(p + ".file", "STL file '" + resolved.string() + "' not found" +
                               (given.is_absolute() ? std::string()
                                                    : " (" + quote(w.file) +
                                                          " is relative to the scene's folder)"));
        if (!fs::is_regular_file(resolved, ec))
          bad(p + ".file", "STL file '" + resolved.string() + "' is not a regular file");
        try {
          read_stl(resolved.string());  // missing, truncated or malformed files stop here
        } catch (const StlError& e) {
          bad(p + ".file", e.what());
        }
        w.file = resolved.string();
        break;
      }
    }
  }

  // names of open boundaries and bodies: default stem<i>, valid, unique among all owners
  auto check_name = [&](std::string& name, const std::string& p, const std::string& stem, std::size_t i) {
    if (!node_of_.count(p + ".name") && !override_of_.count(p + ".name")) name = stem + std::to_string(i);
    if (!valid_name(name))
      bad(p + ".name", "invalid name " + quote(name) + " (use letters, digits, '_', '-' and '.')");
    if (auto [it, fresh] = wall_names.emplace(name, i); !fresh)
      bad(p + ".name", "duplicate name " + quote(name) + " (names are unique among walls, open boundaries and bodies)");
  };
  const double g_norm = cfg.gravity.norm();
  const Vec3 up = g_norm > 0.0 ? Vec3(-cfg.gravity / g_norm) : Vec3::Zero();
  for (std::size_t i = 0; i < cfg.open_boundaries.size(); ++i) {
    OpenBoundarySpec& o = cfg.open_boundaries[i];
    const std::string p = "open_boundary[" + std::to_string(i) + "]";
    check_name(o.name, p, "open", i);
    if (o.axis >= dim_)
      bad(p + ".normal", "normal along " + std::string(kAxis[o.axis]) + " does not exist in " +
                             std::to_string(dim_) + "D");
    for (int d = 0; d < dim_; ++d) {
      if (d == o.axis && o.max[d] != o.min[d])
        bad(p + ".max", "an open boundary is flat along its normal: max." + std::string(kAxis[d]) + " = " +
                            number_text(o.max[d]) + " must equal min." + kAxis[d] + " = " + number_text(o.min[d]));
      if (d != o.axis && !(o.max[d] - o.min[d] >= cfg.dx))
        bad(p + ".max", "max." + std::string(kAxis[d]) + " - min." + kAxis[d] + " = " +
                            number_text(o.max[d] - o.min[d]) + " m must be at least numerics.dx = " +
                            number_text(cfg.dx) + " m");
    }
    check_inside_domain(cfg, o.min, o.max, p, p + ".min", p + ".max");
    const bool has_level = node_of_.count(p + ".level") || override_of_.count(p + ".level");
    if (!(g_norm > 0.0))
      fail(p, p + " (" + quote(o.name) + "): open boundaries need gravity (their pressure is hydrostatic)");
    if (o.kind == OpenBoundarySpec::Kind::Outflow && !has_level)
      fail(p + ".level", p + ".level is required for an outflow (" + quote(o.name) +
                             "): the free-surface height of its imposed pressure");
    if (o.kind == OpenBoundarySpec::Kind::Inflow && !has_level)
      o.level = std::max(o.min.dot(up), o.max.dot(up));
  }

  if (cfg.blocks.empty() && cfg.bodies.bodies.empty())
    fail("fluid_block", "at least one [[fluid_block]] or [[body]] entry is required, found none");
  if (cfg.blocks.empty() && !(cfg.max_dt > 0.0))
    fail("numerics.max_dt", "numerics.max_dt is required in a scene without [[fluid_block]] "
                            "(the fluid's CFL limit does not apply)");

  cfg.bodies.fluid_density = cfg.rho0;
  for (std::size_t i = 0; i < cfg.bodies.bodies.size(); ++i) {
    coupling::BodySpec& b = cfg.bodies.bodies[i];
    using K = coupling::BodySpec::Kind;
    const std::string p = "body[" + std::to_string(i) + "]";
    check_name(b.name, p, "body", i);
    const bool has_density = node_of_.count(p + ".density") || override_of_.count(p + ".density");
    const bool has_mass = node_of_.count(p + ".mass") || override_of_.count(p + ".mass");
    if (has_density == has_mass)
      fail(p, p + " (" + quote(b.name) + "): give exactly one of density and mass" +
                  (has_mass ? ", not both" : ""));
    if ((b.kind == K::Circle || b.kind == K::Polygon) && dim_ != 2)
      bad(p + ".type", "circle and polygon bodies are 2D only (dimension = 3); use sphere, box or stl");
    if ((b.kind == K::Sphere || b.kind == K::Stl) && dim_ != 3)
      bad(p + ".type", "sphere and stl bodies are 3D only (dimension = 2); use circle, box or polygon");
    for (const std::string& l : b.locks)
      if (dim_ == 2 && (l == "z" || l == "rx" || l == "ry"))
        bad(p + ".locks", "lock " + quote(l) + " does not exist in 2D (there: x, y, rz)");
    if (b.kind == K::Stl) {
      const fs::path given(b.file);
      const fs::path resolved = fs::absolute(given.is_absolute() ? given : base_dir_ / given).lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(resolved, ec))
        bad(p + ".file", "STL file '" + resolved.string() + "' not found");
      try {
        read_stl(resolved.string());
      } catch (const StlError& e) {
        bad(p + ".file", e.what());
      }
      b.file = resolved.string();
    }
    // the body's extent (any orientation for boxes) must lie inside the domain
    auto check_extent = [&](const Vec3& centre, double reach, const std::string& key, const std::string& how) {
      for (int d = 0; d < dim_; ++d) {
        const std::string ax = kAxis[d];
        const bool low = centre[d] - reach < cfg.domain_min[d];
        if (!low && !(centre[d] + reach > cfg.domain_max[d])) continue;
        const double edge = low ? centre[d] - reach : centre[d] + reach;
        fail(key, p + " (" + quote(b.name) + ") extends outside the domain: its edge at " + ax + " = " +
                      number_text(edge) + " m (" + key + "." + ax + how + ") " + (low ? "< domain.min." : "> domain.max.") +
                      ax + " = " + number_text(low ? cfg.domain_min[d] : cfg.domain_max[d]));
      }
    };
    if (b.kind == K::Circle || b.kind == K::Sphere)
      check_extent(b.position, b.radius, p + ".position", " +- radius");
    else if (b.kind == K::Box)
      check_extent(b.position, 0.5 * b.size.norm(), p + ".position", " +- half diagonal");
    else if (b.kind == K::Polygon)
      for (const Vec3& q : b.points) check_extent(q, 0.0, p + ".points", "");
  }

  std::map<std::string, std::size_t> probe_names;
  for (std::size_t i = 0; i < cfg.probes.size(); ++i) {
    const ProbeSpec& pr = cfg.probes[i];
    const std::string p = "probe[" + std::to_string(i) + "]";
    if (!valid_name(pr.name))
      bad(p + ".name", "invalid name " + quote(pr.name) +
                           " (use letters, digits, '_', '-' and '.')");
    if (auto [it, fresh] = probe_names.emplace(pr.name, i); !fresh)
      bad(p + ".name", "duplicate probe name " + quote(pr.name) + " (also the name of probe[" +
                           std::to_string(it->second) + "])");
    check_inside_domain(cfg, pr.position, pr.position, p, p + ".position", p + ".position");
  }
}

}  // namespace

Scene parse_scene_string(const std::string& toml_text,
                             const std::vector<std::string>& overrides,
                             const std::string& base_dir, const std::string& source_name) {
  toml::table doc;
  try {
    doc = toml::parse(std::string_view(toml_text), std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw SceneError(one_line(source_name + ":" + std::to_string(b.line) + ":" +
                              std::to_string(b.column) +
                              ": TOML syntax error: " + std::string(e.description())));
  }
  Reader reader(source_name, base_dir);
  for (const std::string& o : overrides) reader.apply_override(doc, o);
  return reader.build(doc);
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(p, ec)) throw SceneError("scene file '" + path + "' not found");
  if (fs::is_directory(p, ec)) throw SceneError("scene file '" + path + "' is a directory");
  std::ifstream in(p, std::ios::binary);
  if (!in) throw SceneError("scene file '" + path + "' cannot be read");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw SceneError("scene file '" + path + "' cannot be read");
  const std::string base = p.parent_path().string();
  return parse_scene_string(text, overrides, base.empty() ? "." : base, path);
}

}  // namespace sph_ale::scene
