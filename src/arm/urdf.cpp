#include "coop/arm/urdf.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <tuple>
#include <utility>

namespace coop {

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& element,
                       const std::string& message) {
  throw UrdfError(source, element, message);
}

// --- names and text in messages --------------------------------------------------------------

/// A name or piece of the file for a message: ASCII control bytes as \xNN, at most
/// `max_bytes` bytes (cut at a UTF-8 character boundary, then "...").
std::string printable(std::string_view s, std::size_t max_bytes = 80) {
  std::string out;
  std::size_t k = 0;
  for (; k < s.size() && out.size() < max_bytes; ++k) {
    const auto c = static_cast<unsigned char>(s[k]);
    if (c < 0x20 || c == 0x7f) {
      out += fmt::format("\\x{:02x}", c);
    } else {
      out += static_cast<char>(c);
    }
  }
  if (k < s.size()) {
    while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
    if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
    out += "...";
  }
  return out;
}

std::string joint_element(const std::string& name) {
  return fmt::format("joint '{}'", printable(name));
}
std::string link_element(const std::string& name) {
  return fmt::format("link '{}'", printable(name));
}

/// "a, b, c" (at most `limit` names, then "… (N in all)").
std::string name_list(const std::vector<std::string>& names, std::size_t limit = 10) {
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < limit; ++k) {
    out += (k ? ", " : "") + printable(names[k]);
  }
  if (names.size() > limit) out += fmt::format(", ... ({} in all)", names.size());
  return out;
}

// --- the text before any XML parser sees it --------------------------------------------------

/// Line and column (1-based, columns in UTF-8 characters) of byte `at`.
std::pair<int, int> line_column(const std::string& text, std::size_t at) {
  int line = 1;
  int column = 1;
  for (std::size_t k = 0; k < at && k < text.size(); ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++column;
    }
  }
  return {line, column};
}

/// Refuses bytes that are not text: NUL and other C0 controls but tab, LF and CR, DEL, and
/// invalid UTF-8. TinyXML (urdfdom's parser) stops at a NUL and, in UTF-8 mode, lets a lead
/// byte swallow the bytes after it; valid UTF-8 keeps its view of the markup equal to ours.
void check_text(const std::string& text, const std::string& source) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t k = 0; k < n;) {
    const unsigned char c = s[k];
    std::size_t length = 1;
    bool valid = true;
    if (c < 0x80) {
      valid = c >= 0x20 ? c != 0x7f : (c == '\t' || c == '\n' || c == '\r');
    } else if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
    } else {
      valid = false;
    }
    for (std::size_t j = 1; valid && j < length; ++j) {
      valid = k + j < n && (s[k + j] & 0xC0) == 0x80;
    }
    // Overlong forms, surrogates and code points above U+10FFFF.
    if (valid && length == 3) {
      valid = !(c == 0xE0 && s[k + 1] < 0xA0) && !(c == 0xED && s[k + 1] >= 0xA0);
    } else if (valid && length == 4) {
      valid = !(c == 0xF0 && s[k + 1] < 0x90) && !(c == 0xF4 && s[k + 1] >= 0x90);
    }
    if (!valid) {
      const auto [line, column] = line_column(text, k);
      fail(source, "",
           fmt::format("not a text URDF file: byte {} (line {}, column {}) is 0x{:02x}, which is "
                       "not UTF-8 text",
                       k + 1, line, column, c));
    }
    k += length;
  }
}

bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// TinyXML's name characters: a letter, '_' or any byte >= 127 first, then also digits, '-',
// '.' and ':' (TiXmlBase::ReadName).
bool is_name_start(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u == '_' || u >= 127;
}
bool is_name_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return is_name_start(c) || (u >= '0' && u <= '9') || u == '-' || u == '.' || u == ':';
}

/// Checks the markup of the whole file, strictly (well-formed XML without a DOCTYPE, quoted
/// attribute values, numeric character references that end with ';'), its element nesting
/// against kMaxUrdfNesting and the attributes per element against kMaxUrdfAttributes, before
/// TinyXML parses it: TinyXML 2.6 recurses once per level of nesting (a deep file overflows the
/// stack), compares each attribute with all earlier ones of its element (200 000 attributes take
/// minutes), reads past the end of the text after an unterminated comment, CDATA section or
/// attribute value, and lets "&#x…;" swallow markup up to the next ';'. What passes here has one
/// reading, TinyXML's and ours.
class XmlCheck {
 public:
  XmlCheck(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  void run() {
    std::size_t p = 0;
    if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) p = 3;  // UTF-8 byte order mark
    bool root_seen = false;
    while (p < s_.size()) {
      if (s_[p] != '<') {
        if (open_.empty() && !is_xml_space(s_[p])) {
          error(p, root_seen ? "text after the root element" : "text before the root element");
        }
        if (s_[p] == '&') check_reference(p);
        ++p;
        continue;
      }
      if (starts(p, "<!--")) {
        p = skip_to(p, p + 4, "-->", "comment");
      } else if (starts(p, "<![CDATA[")) {
        if (open_.empty()) error(p, "CDATA section outside the root element");
        p = skip_to(p, p + 9, "]]>", "CDATA section");
      } else if (starts(p, "<!")) {
        error(p, "<!DOCTYPE> and other <!...> declarations are not supported in a URDF");
      } else if (starts(p, "<?")) {
        p = processing_instruction(p);
      } else if (starts(p, "</")) {
        p = end_tag(p);
      } else {
        if (open_.empty() && root_seen) error(p, "a second root element");
        p = start_tag(p);
        root_seen = true;
      }
    }
    if (!open_.empty()) {
      const Open& o = open_.back();
      error(o.at, fmt::format("element <{}> is not closed", printable(name_at(o))));
    }
    if (!root_seen)
      error(s_.size(), "no XML element (a URDF is <robot name=\"...\"> ... </robot>)");
  }

 private:
  struct Open {
    std::size_t at;    ///< the '<'
    std::size_t name;  ///< first byte of the name
    std::size_t size;  ///< bytes of the name
  };

  [[noreturn]] void error(std::size_t at, const std::string& message) const {
    const auto [line, column] = line_column(s_, at);
    fail(source_, "", fmt::format("line {}, column {}: malformed XML: {}", line, column, message));
  }

  bool starts(std::size_t p, std::string_view what) const {
    return s_.compare(p, what.size(), what) == 0;
  }

  std::string_view name_at(const Open& o) const {
    return std::string_view(s_).substr(o.name, o.size);
  }

  std::size_t read_name(std::size_t p) const {
    if (p >= s_.size() || !is_name_start(s_[p])) return p;
    while (p < s_.size() && is_name_char(s_[p])) ++p;
    return p;
  }

  std::size_t skip_space(std::size_t p) const {
    while (p < s_.size() && is_xml_space(s_[p])) ++p;
    return p;
  }

  std::size_t skip_to(std::size_t at, std::size_t from, std::string_view end,
                      const char* what) const {
    const std::size_t e = s_.find(end, from);
    if (e == std::string::npos) error(at, fmt::format("unterminated {}", what));
    return e + end.size();
  }

  /// "&#digits;" or "&#xhex;" (TinyXML skips from "&#" to the next ';' whatever lies between).
  void check_reference(std::size_t p) const {
    if (!starts(p, "&#")) return;
    std::size_t q = p + 2;
    const bool hex = q < s_.size() && s_[q] == 'x';
    if (hex) ++q;
    const std::size_t digits = q;
    while (q < s_.size() && (hex ? std::isxdigit(static_cast<unsigned char>(s_[q])) != 0
                                 : (s_[q] >= '0' && s_[q] <= '9'))) {
      ++q;
    }
    if (q == digits || q >= s_.size() || s_[q] != ';') {
      error(p, "a character reference must be &#digits; or &#xhex;");
    }
  }

  /// <?xml version="…" encoding="…"?> (values of name characters only: TinyXML reads the
  /// declaration's unknown pseudo-attributes up to whitespace, not up to the quote) or
  /// <?target …?> without '<' or '>' inside.
  std::size_t processing_instruction(std::size_t p) const {
    const std::size_t gt = s_.find('>', p + 2);
    if (gt == std::string::npos || gt < p + 3 || s_[gt - 1] != '?') {
      error(p, "a processing instruction <?...?> must end with '?>' and contain no '>'");
    }
    const std::size_t end = gt - 1;  // the closing '?'
    if (s_.find('<', p + 2) < end) error(p, "'<' inside a processing instruction <?...?>");
    const bool declaration = end >= p + 5 &&
                             std::tolower(static_cast<unsigned char>(s_[p + 2])) == 'x' &&
                             std::tolower(static_cast<unsigned char>(s_[p + 3])) == 'm' &&
                             std::tolower(static_cast<unsigned char>(s_[p + 4])) == 'l';
    if (!declaration) return gt + 1;
    std::size_t q = p + 5;
    while (true) {
      const std::size_t a = skip_space(q);
      if (a == end) break;
      const std::size_t name_end = read_name(a);
      if (a == q || name_end == a) error(a, "malformed <?xml ...?> declaration");
      q = skip_space(name_end);
      if (q >= end || s_[q] != '=') error(q, "expected '=' in the <?xml ...?> declaration");
      q = skip_space(q + 1);
      if (q >= end || (s_[q] != '"' && s_[q] != '\'')) {
        error(q, "expected a quoted value in the <?xml ...?> declaration");
      }
      const char quote = s_[q];
      std::size_t v = q + 1;
      while (v < end && s_[v] != quote && is_name_char(s_[v])) ++v;
      if (v >= end || s_[v] != quote) {
        error(q,
              "a value in the <?xml ...?> declaration must be letters, digits, '.', '-', "
              "'_' or ':'");
      }
      q = v + 1;
    }
    return gt + 1;
  }

  std::size_t end_tag(std::size_t p) {
    const std::size_t name = p + 2;
    const std::size_t name_end = read_name(name);
    if (name_end == name) error(p, "'</' is not followed by an element name");
    const std::size_t q = skip_space(name_end);
    if (q >= s_.size() || s_[q] != '>') error(p, "malformed end tag");
    const std::string_view closing = std::string_view(s_).substr(name, name_end - name);
    if (open_.empty()) {
      error(p, fmt::format("end tag </{}> without a start tag", printable(closing)));
    }
    const Open& o = open_.back();
    if (name_at(o) != closing) {
      const auto [line, column] = line_column(s_, o.at);
      error(p, fmt::format("end tag </{}> does not match <{}> (line {}, column {})",
                           printable(closing), printable(name_at(o)), line, column));
    }
    open_.pop_back();
    return q + 1;
  }

  std::size_t start_tag(std::size_t p) {
    const std::size_t name = p + 1;
    const std::size_t name_end = read_name(name);
    if (name_end == name) {
      error(p, "'<' is not followed by an element name (write &lt; for a '<' in text)");
    }
    const std::string tag = printable(std::string_view(s_).substr(name, name_end - name));
    std::size_t q = name_end;
    for (int attributes = 0;; ++attributes) {
      const std::size_t a = skip_space(q);
      if (a >= s_.size()) error(p, fmt::format("unterminated start tag <{}>", tag));
      if (s_[a] == '/') {
        if (a + 1 >= s_.size() || s_[a + 1] != '>') {
          error(a, fmt::format("'/' not followed by '>' in <{}>", tag));
        }
        return a + 2;
      }
      if (s_[a] == '>') {
        open_.push_back({p, name, name_end - name});
        if (static_cast<int>(open_.size()) > kMaxUrdfNesting) {
          error(p, fmt::format("elements nested deeper than {} levels", kMaxUrdfNesting));
        }
        return a + 1;
      }
      const std::size_t attribute_end = read_name(a);
      if (a == q || attribute_end == a) {
        error(a, fmt::format("expected an attribute, '>' or '/>' in <{}>", tag));
      }
      if (attributes == kMaxUrdfAttributes) {
        error(a, fmt::format("more than {} attributes in <{}>", kMaxUrdfAttributes, tag));
      }
      q = skip_space(attribute_end);
      if (q >= s_.size() || s_[q] != '=') {
        error(q, fmt::format("expected '=' after an attribute name in <{}>", tag));
      }
      q = skip_space(q + 1);
      if (q >= s_.size() || (s_[q] != '"' && s_[q] != '\'')) {
        error(q, fmt::format("attribute values must be quoted in <{}>", tag));
      }
      const char quote = s_[q];
      std::size_t v = q + 1;
      for (; v < s_.size() && s_[v] != quote; ++v) {
        if (s_[v] == '<') error(v, fmt::format("'<' in an attribute value of <{}>", tag));
        if (s_[v] == '&') check_reference(v);
      }
      if (v >= s_.size()) error(q, fmt::format("unterminated attribute value in <{}>", tag));
      q = v + 1;
    }
  }

  const std::string& s_;
  const std::string& source_;
  std::vector<Open> open_;
};

/// The elements and attributes of the URDF XML specification (wiki.ros.org/urdf/XML) that may
/// appear inside each element. Extension elements (`gazebo`, `transmission`, `ros2_control`
/// under <robot>; any element or attribute with a namespace prefix, `drake:…`) are not read, nor
/// checked inside.
struct UrdfSchemaEntry {
  std::string_view element;
  std::vector<std::string_view> children;
  std::vector<std::string_view> attributes;
};

constexpr std::string_view kUrdfExtensions[] = {"gazebo", "transmission", "ros2_control"};

const UrdfSchemaEntry* urdf_schema(std::string_view element) {
  static const UrdfSchemaEntry schema[] = {
      {"robot", {"link", "joint", "material"}, {"name", "version"}},
      {"link", {"inertial", "visual", "collision"}, {"name"}},
      {"inertial", {"origin", "mass", "inertia"}, {}},
      {"visual", {"origin", "geometry", "material"}, {"name"}},
      {"collision", {"origin", "geometry"}, {"name"}},
      {"geometry", {"box", "cylinder", "sphere", "mesh", "capsule"}, {}},
      {"material", {"color", "texture"}, {"name"}},
      {"joint",
       {"origin", "parent", "child", "axis", "calibration", "dynamics", "limit", "mimic",
        "safety_controller"},
       {"name", "type"}},
      {"origin", {}, {"xyz", "rpy"}},
      {"mass", {}, {"value"}},
      {"inertia", {}, {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
      {"box", {}, {"size"}},
      {"cylinder", {}, {"radius", "length"}},
      {"capsule", {}, {"radius", "length"}},
      {"sphere", {}, {"radius"}},
      {"mesh", {}, {"filename", "scale"}},
      {"color", {}, {"rgba"}},
      {"texture", {}, {"filename"}},
      {"parent", {}, {"link"}},
      {"child", {}, {"link"}},
      {"axis", {}, {"xyz"}},
      {"calibration", {}, {"rising", "falling", "reference_position"}},
      {"dynamics", {}, {"damping", "friction"}},
      {"limit", {}, {"lower", "upper", "effort", "velocity"}},
      {"mimic", {}, {"joint", "multiplier", "offset"}},
      {"safety_controller",
       {},
       {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"}},
  };
  for (const UrdfSchemaEntry& e : schema) {
    if (e.element == element) return &e;
  }
  return nullptr;
}

bool has_prefix(std::string_view name) { return name.find(':') != std::string_view::npos; }

bool listed(const std::vector<std::string_view>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

/// "joint 'j1'" / "link 'l'" for the <joint>/<link> an element lies in, else "".
std::string enclosing_element(const TiXmlElement* e) {
  for (const TiXmlNode* n = e; n != nullptr; n = n->Parent()) {
    const TiXmlElement* el = n->ToElement();
    if (el == nullptr) continue;
    const std::string_view tag = el->ValueStr();
    if (tag != "joint" && tag != "link") continue;
    if (el->Parent() == nullptr || el->Parent()->ValueStr() != "robot") continue;
    const char* name = el->Attribute("name");
    return tag == "joint" ? joint_element(name != nullptr ? name : "")
                          : link_element(name != nullptr ? name : "");
  }
  return {};
}

/// Refuses an element or attribute the URDF specification does not have where it stands: a
/// misspelt <orign> or <dynamcs> that urdfdom would skip without a word, leaving the default
/// it stands for (a zero origin, no damping). The message names the element, its line and the
/// names allowed there. TinyXML parses the text that XmlCheck accepted.
void check_urdf_schema(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (robot == nullptr) return;  // urdfdom says what is wrong
  auto names = [](const std::vector<std::string_view>& list) {
    std::string out;
    for (std::string_view n : list) out += fmt::format("{}<{}>", out.empty() ? "" : ", ", n);
    return out.empty() ? std::string("none") : out;
  };
  std::vector<const TiXmlElement*> stack{robot};
  while (!stack.empty()) {
    const TiXmlElement* e = stack.back();
    stack.pop_back();
    const UrdfSchemaEntry* entry = urdf_schema(e->ValueStr());
    for (const TiXmlAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string_view name = a->NameTStr();
      if (has_prefix(name) || name.substr(0, 5) == "xmlns" || listed(entry->attributes, name)) {
        continue;
      }
      std::string attrs;
      for (std::string_view n : entry->attributes)
        attrs += (attrs.empty() ? "" : ", ") + std::string(n);
      fail(source, enclosing_element(e),
           fmt::format("line {}: <{}> has no attribute '{}' in the URDF specification "
                       "(attributes of <{}>: {})",
                       e->Row(), printable(e->ValueStr()), printable(name), e->ValueStr(),
                       attrs.empty() ? std::string("none") : attrs));
    }
    for (const TiXmlElement* c = e->FirstChildElement(); c != nullptr;
         c = c->NextSiblingElement()) {
      const std::string_view tag = c->ValueStr();
      if (has_prefix(tag)) continue;
      if (e == robot && std::find(std::begin(kUrdfExtensions), std::end(kUrdfExtensions), tag) !=
                            std::end(kUrdfExtensions)) {
        continue;
      }
      if (!listed(entry->children, tag) || urdf_schema(tag) == nullptr) {
        fail(source, enclosing_element(c),
             fmt::format("line {}: <{}> is not an element of <{}> in the URDF specification "
                         "(elements of <{}>: {}{}); a misspelt element would be skipped, "
                         "leaving its default",
                         c->Row(), printable(tag), e->ValueStr(), e->ValueStr(),
                         names(entry->children),
                         e == robot ? "; extensions <gazebo>, <transmission>, <ros2_control> "
                                      "and namespaced elements are not read"
                                    : ""));
      }
      stack.push_back(c);
    }
  }
}

/// Refuses joints that form a loop (parent → child edges of the <joint> elements of <robot>, as
/// urdfdom reads them) before urdfdom builds its link tree: urdfdom's links own their children
/// through shared_ptr, so a loop is an ownership cycle that it leaks when it then gives up on
/// the file (e.g. "Two root links found") and returns nothing. TinyXML parses the text that
/// XmlCheck accepted.
void check_joint_loops(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (robot == nullptr) return;  // urdfdom says what is wrong
  // parent link → (child link, joint name)
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> below;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* p = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* c = child != nullptr ? child->Attribute("link") : nullptr;
    const char* name = j->Attribute("name");
    if (p != nullptr && c != nullptr) below[p].emplace_back(c, name != nullptr ? name : "");
  }
  // Depth-first search without recursion; 1 = on the current path, 2 = done.
  std::map<std::string, int> state;
  for (const auto& [start, unused] : below) {
    if (state[start] != 0) continue;
    std::vector<std::pair<std::string, std::size_t>> stack{{start, 0}};
    state[start] = 1;
    while (!stack.empty()) {
      auto& [link, next] = stack.back();
      const auto it = below.find(link);
      if (it == below.end() || next == it->second.size()) {
        state[link] = 2;
        stack.pop_back();
        continue;
      }
      const auto& [child, joint] = it->second[next++];
      int& s = state[child];
      if (s == 1) {
        fail(source, joint_element(joint),
             fmt::format("the joints form a loop through link '{}' (a URDF is a tree)",
                         printable(child)));
      }
      if (s == 0) {
        s = 1;
        stack.emplace_back(child, 0);
      }
    }
  }
}

// --- urdfdom ---------------------------------------------------------------------------------

/// console_bridge output handler that keeps the messages.
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    messages.push_back(text);
  }
  std::vector<std::string> messages;
};

/// urdfdom's model with its links' shared_ptr references to each other dropped on destruction
/// (a loop of joints, refused before urdfdom runs, would otherwise be an ownership cycle).
struct Model {
  urdf::ModelInterfaceSharedPtr urdf;
  Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  ~Model() {
    if (!urdf) return;
    for (auto& [name, link] : urdf->links_) {
      if (!link) continue;
      link->child_links.clear();
      link->child_joints.clear();
      link->parent_joint.reset();
    }
  }
};

/// The first "joint [x]", "link [x]" or "link 'x'" in urdfdom's messages, as an element.
std::string element_in(const std::vector<std::string>& messages) {
  for (const std::string& m : messages) {
    std::string lower = m;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::size_t best = std::string::npos;
    std::string element;
    for (const auto& [pattern, open, close, kind] :
         {std::tuple{"joint [", '[', ']', "joint"}, std::tuple{"link [", '[', ']', "link"},
          std::tuple{"link '", '\'', '\'', "link"}}) {
      const std::size_t at = lower.find(pattern);
      if (at == std::string::npos || at >= best) continue;
      const std::size_t from = lower.find(open, at) + 1;
      const std::size_t to = m.find(close, from);
      if (to == std::string::npos) continue;
      best = at;
      element =
          fmt::format("{} '{}'", kind, printable(std::string_view(m).substr(from, to - from)));
    }
    if (!element.empty()) return element;
  }
  return {};
}

/// urdfdom's parse, its errors captured. Two faults of urdfdom 3.0 shape it:
///  - it passes parts of the file to printf as the format (CONSOLE_BRIDGE_logError(e.what())
///    with the unreadable number in e.what()), so a '%' in the file is read as a conversion
///    ("%n" writes to memory, "%s" reads through a wild pointer). The parse whose messages are
///    captured reads a copy with every '%' replaced by '?'; when the file has a '%', the model
///    comes from a second parse of the file itself with console_bridge's level at NONE, where
///    nothing is formatted.
///  - it logs an error for a <link> whose <inertial>, <visual> or <collision> it cannot read and
///    keeps the link with default values (an unreadable <mass> becomes 0 kg). Any error it
///    logs therefore rejects the file, with its messages.
/// Nothing reaches the terminal. console_bridge's handler and level are global: a mutex
/// serializes the parses and both are restored.
void parse_with_urdfdom(const std::string& xml, const std::string& source, Model& out) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  Capture capture;
  struct Restore {
    console_bridge::LogLevel level = console_bridge::getLogLevel();
    console_bridge::OutputHandler* handler = console_bridge::getOutputHandler();
    ~Restore() {
      console_bridge::useOutputHandler(handler);
      console_bridge::setLogLevel(level);
    }
  } restore;
  std::string failure;
  try {
    const bool has_percent = xml.find('%') != std::string::npos;
    std::string masked;
    if (has_percent) {
      masked = xml;
      std::replace(masked.begin(), masked.end(), '%', '?');
    }
    console_bridge::useOutputHandler(&capture);
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    out.urdf = urdf::parseURDF(has_percent ? masked : xml);
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
    if (!out.urdf || !capture.messages.empty()) {
      std::string said;
      for (const std::string& m : capture.messages) said += (said.empty() ? "" : "; ") + m;
      if (said.empty()) said = "(no message)";
      if (has_percent) said += " ('%' shown as '?')";
      throw UrdfError(source, element_in(capture.messages),
                      fmt::format("urdfdom could not read the URDF: {}", printable(said, 600)));
    }
    if (has_percent) {
      Model exact;
      exact.urdf = urdf::parseURDF(xml);
      if (!exact.urdf) {
        throw UrdfError(source, "", "urdfdom could not read the URDF (no message)");
      }
      std::swap(out.urdf, exact.urdf);
    }
    return;
  } catch (const UrdfError&) {
    throw;
  } catch (const std::exception& e) {
    failure = e.what();
  }
  throw UrdfError(source, "", fmt::format("urdfdom failed: {}", printable(failure)));
}

// --- from urdfdom's model to the chain -------------------------------------------------------

/// urdfdom keeps an origin's rpy as the unit quaternion of R_z(yaw) R_y(pitch) R_x(roll); its
/// matrix is pose_from_xyz_rpy(xyz, rpy).R to rounding, without a round trip through angles.
Pose<Spatial> to_pose(const urdf::Pose& X) {
  const Eigen::Quaterniond q(X.rotation.w, X.rotation.x, X.rotation.y, X.rotation.z);
  return {q.toRotationMatrix(), Eigen::Vector3d(X.position.x, X.position.y, X.position.z)};
}

bool finite(const Pose<Spatial>& X) { return X.R.allFinite() && X.p.allFinite(); }

/// Principal moments of a symmetric 3×3 inertia must be ≥ 0 and satisfy I_1 + I_2 ≥ I_3 (the
/// slack of ChainModel::validate(), 1e-12 of the largest entry, for rounding).
void check_inertia_tensor(const Eigen::Matrix3d& I, const std::string& source,
                          const std::string& element) {
  const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
  const Eigen::Vector3d l =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double slack = 1e-12 * scale;
  const std::string tensor = fmt::format("ixx={:g} ixy={:g} ixz={:g} iyy={:g} iyz={:g} izz={:g}",
                                         I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2));
  if (l[0] < -slack) {
    fail(source, element,
         fmt::format("<inertia {}> is not positive semi-definite (principal moments {:.6g}, "
                     "{:.6g}, {:.6g} kg m^2)",
                     tensor, l[0], l[1], l[2]));
  }
  if (l[0] + l[1] < l[2] - slack) {
    fail(source, element,
         fmt::format("<inertia {}> violates the triangle inequality: principal moments {:.6g} + "
                     "{:.6g} < {:.6g} kg m^2 (no mass distribution has them)",
                     tensor, l[0], l[1], l[2]));
  }
}

/// The link's <inertial> in the link frame: c = origin xyz, I_c = R I Rᵀ with R the origin's
/// rotation and I = [ixx ixy ixz; ixy iyy iyz; ixz iyz izz] in the inertial frame. Empty for a
/// link without <inertial> or with mass 0 and a zero tensor (a frame).
std::optional<Inertia<Spatial>> link_inertia(const urdf::Link& link, const std::string& source) {
  if (!link.inertial) return std::nullopt;
  const urdf::Inertial& in = *link.inertial;
  const std::string element = link_element(link.name);
  const Pose<Spatial> X = to_pose(in.origin);
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!std::isfinite(in.mass) || !I.allFinite() || !finite(X)) {
    fail(source, element, "<inertial> has a value that is not finite");
  }
  if (!(in.mass >= 0.0)) {
    fail(source, element, fmt::format("<mass value> must be >= 0 kg, got {:g}", in.mass));
  }
  if (in.mass == 0.0) {
    if (!I.isZero(0.0)) {
      fail(source, element,
           "<mass value=\"0\"> with a nonzero <inertia>: rotational inertia needs mass");
    }
    return std::nullopt;
  }
  check_inertia_tensor(I, source, element);
  return Inertia<Spatial>{in.mass, X.p, X.R * I * X.R.transpose()};
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

/// The joints by child and by parent link (parents' joints in joint-name order), and the check
/// urdfdom omits: a link that is the child of two joints (urdfdom keeps the last). Loops are
/// refused before urdfdom runs (check_joint_loops()).
struct Graph {
  std::map<std::string, const urdf::Joint*> parent;
  std::map<std::string, std::vector<const urdf::Joint*>> children;

  Graph(const urdf::ModelInterface& model, const std::string& source) {
    for (const auto& [name, joint] : model.joints_) {
      const auto [it, inserted] = parent.emplace(joint->child_link_name, joint.get());
      if (!inserted) {
        fail(source, link_element(joint->child_link_name),
             fmt::format("is the child of two joints, '{}' and '{}' (a URDF is a tree)",
                         printable(it->second->name), printable(joint->name)));
      }
      children[joint->parent_link_name].push_back(joint.get());
    }
  }

  const std::vector<const urdf::Joint*>& below(const std::string& link) const {
    static const std::vector<const urdf::Joint*> none;
    const auto it = children.find(link);
    return it == children.end() ? none : it->second;
  }
};

[[noreturn]] void loop_through(const std::string& source, const std::string& link) {
  fail(source, link_element(link), "the joints form a loop through this link (a URDF is a tree)");
}

std::vector<std::string> leaves_below(const Graph& g, const std::string& base,
                                      const std::string& source) {
  std::vector<std::string> leaves;
  std::vector<std::string> stack{base};
  std::set<std::string> seen;
  while (!stack.empty()) {
    const std::string link = stack.back();
    stack.pop_back();
    // A link seen twice would be a loop, which check_joint_loops() refused already.
    if (!seen.insert(link).second) loop_through(source, link);
    const auto& joints = g.below(link);
    if (joints.empty() && link != base) leaves.push_back(link);
    for (const urdf::Joint* j : joints) stack.push_back(j->child_link_name);
  }
  std::sort(leaves.begin(), leaves.end());
  return leaves;
}

class ChainBuilder {
 public:
  ChainBuilder(const urdf::ModelInterface& urdf, const Graph& graph, const std::string& source,
               UrdfInfo& info)
      : urdf_(urdf), graph_(graph), source_(source), info_(info) {}

  ChainModel<Spatial> build(const std::vector<const urdf::Joint*>& path,
                            const UrdfOptions& options) {
    for (const urdf::Joint* j : path) on_path_.insert(j);
    ChainModel<Spatial> model;
    model.name = urdf_.getName();
    model.base = options.placement;
    // X: the current link's frame in the current body's frame (the base's before the first
    // moving joint); fixed: the fixed joints folded since that body's joint.
    Pose<Spatial> X;
    std::vector<std::string> folded;
    add_links(info_.base, X, -1);
    for (const urdf::Joint* j : path) {
      const Pose<Spatial> X_PJ = to_pose(j->parent_to_joint_origin_transform);
      if (!finite(X_PJ)) fail(source_, joint_element(j->name), "<origin> is not finite");
      if (j->type == urdf::Joint::FIXED) {
        X = X * X_PJ;
        folded.push_back(j->name);
        if (!finite(X)) {
          fail(source_, joint_element(j->name),
               "the fixed joints folded up to this one give a transform that is not finite");
        }
        add_links(j->child_link_name, X, static_cast<int>(model.joints.size()) - 1);
        continue;
      }
      if (!model.joints.empty()) finish_body(model);
      if (model.nq() == kMaxJoints) {
        fail(source_, joint_element(j->name),
             fmt::format("the chain from link '{}' to link '{}' has more than {} moving joints",
                         printable(info_.base), printable(info_.tip), kMaxJoints));
      }
      ChainJoint<Spatial> joint = moving_joint(*j);
      joint.placement = X * X_PJ;
      if (!finite(joint.placement)) {
        fail(source_, joint_element(j->name),
             fmt::format("the placement (origin after the fixed joints {}) is not finite",
                         name_list(folded)));
      }
      model.joints.push_back(joint);
      model.bodies.emplace_back();
      info_.body_links.emplace_back();
      X = Pose<Spatial>::identity();
      folded.clear();
      add_links(j->child_link_name, X, model.nq() - 1);
    }
    if (model.joints.empty()) {
      fail(source_, "",
           fmt::format("no moving joint between link '{}' and link '{}' (only fixed joints)",
                       printable(info_.base), printable(info_.tip)));
    }
    finish_body(model);
    model.tip = X * options.tool;
    if (!finite(model.tip)) {
      fail(source_, link_element(info_.tip), "the tip frame (fixed joints, tool) is not finite");
    }
    // Σ |p_k| + |p_tip| bounds every body origin's distance from the base at any q of the
    // revolute joints: finite, or forward kinematics overflows.
    double length = model.tip.p.norm();
    for (const ChainJoint<Spatial>& j : model.joints) length += j.placement.p.norm();
    if (!std::isfinite(length)) {
      fail(source_, "",
           "the distances along the chain (joint origins and tip) add up to more than the "
           "largest double");
    }
    return model;
  }

 private:
  ChainJoint<Spatial> moving_joint(const urdf::Joint& j) const {
    const std::string element = joint_element(j.name);
    ChainJoint<Spatial> out;
    out.name = j.name;
    switch (j.type) {
      case urdf::Joint::REVOLUTE: out.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: out.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: out.type = JointType::kPrismatic; break;
      default:
        fail(source_, element,
             fmt::format("a {} joint cannot be part of the chain from link '{}' to link '{}' "
                         "(chains have revolute, continuous, prismatic and fixed joints)",
                         type_name(j.type), printable(info_.base), printable(info_.tip)));
    }
    if (j.mimic) {
      fail(source_, element,
           fmt::format("<mimic joint=\"{}\">: mimic joints are not supported on the chain",
                       printable(j.mimic->joint_name)));
    }
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    const double norm = axis.norm();
    if (!axis.allFinite() || !std::isfinite(norm) || !(norm > 1e-12)) {
      fail(source_, element,
           fmt::format("<axis xyz=\"{:g} {:g} {:g}\">: the axis must be a nonzero vector", axis.x(),
                       axis.y(), axis.z()));
    }
    out.axis = axis / norm;
    const bool linear = out.type == JointType::kPrismatic;
    const char* position_unit = linear ? "m" : "rad";
    if (j.limits) {
      const urdf::JointLimits& l = *j.limits;
      if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || !std::isfinite(l.velocity) ||
          !std::isfinite(l.effort)) {
        fail(source_, element, "<limit> has a value that is not finite");
      }
      if (out.type != JointType::kContinuous) {
        if (l.lower > l.upper) {
          fail(source_, element,
               fmt::format("<limit lower=\"{:g}\" upper=\"{:g}\">: lower is above upper {}",
                           l.lower, l.upper, position_unit));
        }
        out.limits.lower = l.lower;
        out.limits.upper = l.upper;
      }
      if (!(l.velocity > 0.0)) {
        fail(source_, element,
             fmt::format("<limit velocity=\"{:g}\"> must be > 0 {}/s", l.velocity, position_unit));
      }
      if (!(l.effort > 0.0)) {
        fail(source_, element,
             fmt::format("<limit effort=\"{:g}\"> must be > 0 {}", l.effort, linear ? "N" : "N m"));
      }
      out.limits.velocity = l.velocity;
      out.limits.effort = l.effort;
    }
    if (j.dynamics) {
      const urdf::JointDynamics& d = *j.dynamics;
      if (!std::isfinite(d.damping) || !(d.damping >= 0.0)) {
        fail(source_, element, fmt::format("<dynamics damping=\"{:g}\"> must be >= 0", d.damping));
      }
      if (!std::isfinite(d.friction) || !(d.friction >= 0.0)) {
        fail(source_, element,
             fmt::format("<dynamics friction=\"{:g}\"> must be >= 0", d.friction));
      }
      out.damping = d.damping;
      out.friction = d.friction;
    }
    return out;
  }

  /// Adds `link` (its frame X_BL in body `body`'s frame) and every link rigidly fixed to it
  /// off the path to body `body`: inertias transformed into the body frame and summed
  /// (Inertia::operator+, parallel-axis theorem). body −1 is the base: names only.
  void add_links(const std::string& link, const Pose<Spatial>& X_BL, int body) {
    std::vector<std::pair<std::string, Pose<Spatial>>> stack{{link, X_BL}};
    while (!stack.empty()) {
      const auto [name, X] = stack.back();
      stack.pop_back();
      if (!visited_.insert(name).second) loop_through(source_, name);  // as in leaves_below()
      if (body < 0) {
        if (name != info_.base) info_.fixed_to_base.push_back(name);
      } else {
        info_.body_links[static_cast<std::size_t>(body)].push_back(name);
        const urdf::LinkConstSharedPtr l = urdf_.getLink(name);
        if (const std::optional<Inertia<Spatial>> I =
                l ? link_inertia(*l, source_) : std::nullopt) {
          Inertia<Spatial>& sum = bodies_pending(body);
          const Inertia<Spatial> in_body = I->transformed(X);
          sum = sum.mass > 0.0 ? sum + in_body : in_body;
        }
      }
      const auto& joints = graph_.below(name);
      // Reverse, so that the stack visits side branches in joint-name order.
      for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
        const urdf::Joint* j = *it;
        if (on_path_.count(j) != 0) continue;
        if (j->type != urdf::Joint::FIXED) {
          info_.ignored.push_back(j->child_link_name);
          continue;
        }
        const Pose<Spatial> X_child = X * to_pose(j->parent_to_joint_origin_transform);
        if (!finite(X_child)) {
          fail(source_, joint_element(j->name), "<origin> gives a transform that is not finite");
        }
        stack.emplace_back(j->child_link_name, X_child);
      }
    }
  }

  Inertia<Spatial>& bodies_pending(int body) {
    if (pending_.size() <= static_cast<std::size_t>(body)) {
      pending_.resize(static_cast<std::size_t>(body) + 1);
    }
    return pending_[static_cast<std::size_t>(body)];
  }

  /// The last body's merged inertia into the model, checked: mass > 0, finite.
  void finish_body(ChainModel<Spatial>& model) {
    const auto k = static_cast<std::size_t>(model.nq() - 1);
    const ChainJoint<Spatial>& joint = model.joints[k];
    const std::vector<std::string>& links = info_.body_links[k];
    const Inertia<Spatial> I = bodies_pending(static_cast<int>(k));
    const std::string element = link_element(links.front());
    if (!std::isfinite(I.mass) || !I.com.allFinite() || !I.I_c.allFinite()) {
      fail(source_, element,
           fmt::format("the inertia of the body moved by joint '{}' (links {}) is not finite "
                       "(values too large)",
                       printable(joint.name), name_list(links)));
    }
    if (!(I.mass > 0.0)) {
      fail(source_, element,
           fmt::format("the body moved by joint '{}' (links {}) has no mass: give one of its "
                       "links an <inertial> with <mass value> > 0",
                       printable(joint.name), name_list(links)));
    }
    model.bodies[k] = I;
  }

  const urdf::ModelInterface& urdf_;
  const Graph& graph_;
  const std::string& source_;
  UrdfInfo& info_;
  std::set<const urdf::Joint*> on_path_;
  std::set<std::string> visited_;
  std::vector<Inertia<Spatial>> pending_;
};

std::vector<std::string> all_links(const urdf::ModelInterface& model) {
  std::vector<std::string> names;
  for (const auto& [name, link] : model.links_) names.push_back(name);
  return names;
}

}  // namespace

UrdfError::UrdfError(std::string file, std::string element, std::string message)
    : std::runtime_error(element.empty() ? file + ": " + message
                                         : file + ": " + element + ": " + message),
      file_(std::move(file)),
      element_(std::move(element)),
      message_(std::move(message)) {}

ChainModel<Spatial> parse_urdf(const std::string& xml, const std::string& source,
                               const UrdfOptions& options, UrdfInfo* info_out) {
  if (xml.size() > kMaxUrdfBytes) {
    fail(source, "", fmt::format("the URDF is larger than {} bytes (16 MiB)", kMaxUrdfBytes));
  }
  check_text(xml, source);
  XmlCheck(xml, source).run();
  check_urdf_schema(xml, source);
  check_joint_loops(xml, source);
  Model parsed;
  parse_with_urdfdom(xml, source, parsed);
  const urdf::ModelInterface& urdf = *parsed.urdf;
  const Graph graph(urdf, source);

  UrdfInfo info;
  info.robot = urdf.getName();
  info.base = options.base.empty() ? urdf.getRoot()->name : options.base;
  if (!urdf.getLink(info.base)) {
    fail(source, link_element(info.base),
         fmt::format("no such link (base); the URDF's links: {}", name_list(all_links(urdf))));
  }
  if (options.tip.empty()) {
    const std::vector<std::string> leaves = leaves_below(graph, info.base, source);
    if (leaves.size() != 1) {
      fail(source, "",
           leaves.empty()
               ? fmt::format("no tip link given, and link '{}' has no links below it",
                             printable(info.base))
               : fmt::format("no tip link given, and the tree below link '{}' has {} leaf links "
                             "({}): name the tip",
                             printable(info.base), leaves.size(), name_list(leaves)));
    }
    info.tip = leaves.front();
  } else {
    info.tip = options.tip;
  }
  if (!urdf.getLink(info.tip)) {
    fail(source, link_element(info.tip),
         fmt::format("no such link (tip); the URDF's links: {}", name_list(all_links(urdf))));
  }
  if (info.tip == info.base) {
    fail(source, link_element(info.tip), "the tip link is the base link: no joints between");
  }
  // The path, found from the tip up (a tree: one parent per link, no loops).
  std::vector<const urdf::Joint*> path;
  for (std::string link = info.tip; link != info.base;) {
    const auto p = graph.parent.find(link);
    if (p == graph.parent.end()) {
      fail(source, link_element(info.tip),
           fmt::format("is not below the base link '{}' (the root above it is '{}')",
                       printable(info.base), printable(link)));
    }
    path.push_back(p->second);
    if (path.size() > graph.parent.size()) loop_through(source, link);  // as in leaves_below()
    link = p->second->parent_link_name;
  }
  std::reverse(path.begin(), path.end());

  ChainModel<Spatial> model = ChainBuilder(urdf, graph, source, info).build(path, options);
  try {
    model.validate();
  } catch (const std::invalid_argument& e) {
    fail(source, "", e.what());
  }
  if (info_out != nullptr) *info_out = std::move(info);
  return model;
}

ChainModel<Spatial> load_urdf(const std::string& path, const UrdfOptions& options, UrdfInfo* info) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    fail(path, "", "cannot read the URDF file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    fail(path, "",
         fmt::format("cannot open the URDF file: {}", std::filesystem::exists(path, ec)
                                                          ? "permission denied or unreadable"
                                                          : "no such file"));
  }
  // Read at most one byte more than the limit: a FIFO or /dev/zero has no size.
  std::string text;
  std::array<char, 65536> chunk{};
  while (text.size() <= kMaxUrdfBytes && in) {
    in.read(chunk.data(),
            static_cast<std::streamsize>(std::min(chunk.size(), kMaxUrdfBytes + 1 - text.size())));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) fail(path, "", "cannot read the URDF file");
  if (text.size() > kMaxUrdfBytes) {
    fail(path, "", fmt::format("the URDF file is larger than {} bytes (16 MiB)", kMaxUrdfBytes));
  }
  return parse_urdf(text, path, options, info);
}

}  // namespace coop
