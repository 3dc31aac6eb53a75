#include "runtime/plan_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "runtime/plan_writer.h"

namespace tampc::runtime {
namespace {

using frontend::DiagKind;
using frontend::Span;

// ---------------------------------------------------------------------------------------------
// A JSON tree with source spans. nlohmann::json keeps no positions, so the tree is built from its
// SAX events while an input iterator counts the bytes the lexer has consumed. When an event
// arrives, the lexer has just read the value's last byte; it has read one byte more after a
// number (its lookahead). spanOf* below turn that end offset into the value's span by scanning
// back over text the lexer has already accepted, so the scan cannot run past the value.

struct JsonNode;
struct JsonMember;

struct JsonNode {
  enum class Kind { Null, Bool, Integer, Unsigned, Float, String, Array, Object };
  Kind kind = Kind::Null;
  Span span;
  std::string text;         // String
  std::int64_t integer = 0;  // Integer; Bool (0 or 1)
  std::vector<JsonNode> elements;   // Array
  std::vector<JsonMember> members;  // Object, in file order

  const JsonNode* member(std::string_view key) const;
};

struct JsonMember {
  std::string key;
  Span keySpan;
  JsonNode value;
};

const JsonNode* JsonNode::member(std::string_view key) const {
  for (const auto& m : members)
    if (m.key == key) return &m.value;
  return nullptr;
}

const char* kindName(JsonNode::Kind kind) {
  switch (kind) {
    case JsonNode::Kind::Null: return "`null`";
    case JsonNode::Kind::Bool: return "a boolean";
    case JsonNode::Kind::Integer:
    case JsonNode::Kind::Unsigned: return "an integer";
    case JsonNode::Kind::Float: return "a number with a fraction or exponent";
    case JsonNode::Kind::String: return "a string";
    case JsonNode::Kind::Array: return "an array";
    case JsonNode::Kind::Object: return "an object";
  }
  return "a value";
}

// A name as a message shows it: control characters (JSON may encode even NUL) escaped.
std::string shown(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      out += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
    else
      out.push_back(c);
  }
  return out;
}

class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* at, std::size_t* consumed) : at_(at), consumed_(consumed) {}
  reference operator*() const { return *at_; }
  CountingIterator& operator++() {
    ++at_;
    ++*consumed_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& other) const { return at_ == other.at_; }
  bool operator!=(const CountingIterator& other) const { return at_ != other.at_; }

 private:
  const char* at_;
  std::size_t* consumed_;
};

// Plans nest five levels deep (a call's route argument); the limit keeps the tree (and its recursive destructor) shallow
// whatever the input.
constexpr std::size_t kMaxDepth = 32;

class TreeBuilder {
 public:
  using json = nlohmann::json;

  TreeBuilder(frontend::FileId file, std::string_view text, frontend::Diagnostics& diags)
      : file_(file), text_(text), diags_(diags) {}

  std::size_t consumed = 0;  // advanced by the CountingIterator
  std::optional<JsonNode> root;

  bool null() { return value(leaf(JsonNode::Kind::Null, 4)); }
  bool boolean(bool b) {
    JsonNode node = leaf(JsonNode::Kind::Bool, b ? 4 : 5);
    node.integer = b ? 1 : 0;
    return value(std::move(node));
  }
  bool number_integer(json::number_integer_t n) {
    JsonNode node = number(JsonNode::Kind::Integer);
    node.integer = n;
    return value(std::move(node));
  }
  bool number_unsigned(json::number_unsigned_t n) {
    if (n <= static_cast<json::number_unsigned_t>(INT64_MAX)) {
      JsonNode node = number(JsonNode::Kind::Integer);
      node.integer = static_cast<std::int64_t>(n);
      return value(std::move(node));
    }
    return value(number(JsonNode::Kind::Unsigned));
  }
  // nlohmann reads an integer beyond uint64 as a float; its text tells the two apart.
  bool number_float(json::number_float_t, const json::string_t& text) {
    bool integral = text.find_first_of(".eE") == json::string_t::npos;
    return value(number(integral ? JsonNode::Kind::Unsigned : JsonNode::Kind::Float));
  }
  bool string(json::string_t& s) {
    JsonNode node;
    node.kind = JsonNode::Kind::String;
    node.span = stringSpan();
    node.text = std::move(s);
    return value(std::move(node));
  }
  bool binary(json::binary_t&) { return false; }  // never produced by the JSON lexer

  bool start_object(std::size_t) { return open(JsonNode::Kind::Object); }
  bool start_array(std::size_t) { return open(JsonNode::Kind::Array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& k) {
    Span span = stringSpan();
    Frame& frame = stack_.back();
    if (frame.node.member(k) != nullptr) {
      diags_.error(DiagKind::PlanMalformed, span, "the field `{}` is given twice", shown(k));
      return false;
    }
    frame.key = std::move(k);
    frame.keySpan = span;
    return true;
  }

  // `position` counts the bytes read, up to the offending byte or the end of the offending
  // token. The lexer restarts `lastToken` only at strings and numbers (for `{} x` it is the
  // whole `{} x`), so only those mark the token's start; otherwise the last byte read does.
  bool parse_error(std::size_t position, const std::string& lastToken, const nlohmann::detail::exception& error) {
    std::size_t endOffset = std::min(position, text_.size());
    std::size_t begin = endOffset > 0 ? endOffset - 1 : 0;
    bool stringOrNumber = !lastToken.empty() && (lastToken[0] == '"' || lastToken[0] == '-' ||
                                                 (lastToken[0] >= '0' && lastToken[0] <= '9'));
    if (stringOrNumber && lastToken.size() <= endOffset &&
        text_.substr(endOffset - lastToken.size(), lastToken.size()) == lastToken)
      begin = endOffset - lastToken.size();
    std::string message = error.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..."
    if (auto column = message.find("column "); column != std::string::npos)
      if (auto colon = message.find(": ", column); colon != std::string::npos) message = message.substr(colon + 2);
    // "; last read: '...'" repeats what the caret line shows, and misleads after `{` or `,`.
    if (auto lastRead = message.find("; last read: '"); lastRead != std::string::npos)
      if (auto quote = message.rfind('\''); quote > lastRead + 13) message.erase(lastRead, quote + 1 - lastRead);
    diags_.error(DiagKind::PlanMalformed, span(begin, std::max(begin, endOffset)), "invalid JSON: {}", message);
    return false;
  }

 private:
  struct Frame {
    JsonNode node;
    std::string key;
    Span keySpan;
  };

  Span span(std::size_t begin, std::size_t end) const {
    return Span{file_, static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(end)};
  }
  std::size_t end() const { return std::min(consumed, text_.size()); }

  JsonNode leaf(JsonNode::Kind kind, std::size_t length) {
    JsonNode node;
    node.kind = kind;
    std::size_t e = end();
    node.span = span(e >= length ? e - length : 0, e);
    return node;
  }

  static bool numberChar(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E'; }

  JsonNode number(JsonNode::Kind kind) {
    std::size_t e = end();
    if (e > 0 && !numberChar(text_[e - 1])) --e;  // the lookahead byte
    std::size_t b = e;
    while (b > 0 && numberChar(text_[b - 1])) --b;
    JsonNode node;
    node.kind = kind;
    node.span = span(b, e);
    return node;
  }

  // The string just read ends with its closing quote; its opening quote is the nearest earlier
  // quote not escaped by an odd run of backslashes.
  Span stringSpan() const {
    std::size_t e = end();
    std::size_t b = e >= 2 ? e - 2 : 0;
    while (b > 0) {
      if (text_[b] == '"') {
        std::size_t backslashes = 0;
        while (backslashes < b && text_[b - 1 - backslashes] == '\\') ++backslashes;
        if (backslashes % 2 == 0) break;
      }
      --b;
    }
    return span(b, e);
  }

  bool open(JsonNode::Kind kind) {
    std::size_t e = end();
    if (stack_.size() >= kMaxDepth) {
      diags_.error(DiagKind::PlanMalformed, span(e > 0 ? e - 1 : 0, e),
                   "the JSON nests deeper than {} levels, which no plan does", kMaxDepth);
      return false;
    }
    Frame frame;
    frame.node.kind = kind;
    frame.node.span = span(e > 0 ? e - 1 : 0, e);
    stack_.push_back(std::move(frame));
    return true;
  }

  bool close() {
    JsonNode node = std::move(stack_.back().node);
    stack_.pop_back();
    node.span.end = static_cast<std::uint32_t>(end());
    return value(std::move(node));
  }

  bool value(JsonNode node) {
    if (stack_.empty()) {
      root = std::move(node);
    } else if (Frame& parent = stack_.back(); parent.node.kind == JsonNode::Kind::Array) {
      parent.node.elements.push_back(std::move(node));
    } else {
      parent.node.members.push_back({std::move(parent.key), parent.keySpan, std::move(node)});
    }
    return true;
  }

  frontend::FileId file_;
  std::string_view text_;
  frontend::Diagnostics& diags_;
  std::vector<Frame> stack_;
};

// ---------------------------------------------------------------------------------------------
// The plan format on top of the tree.

class Decoder {
 public:
  Decoder(const world::World& world, frontend::Diagnostics& diags, const ActionSignatures* actions)
      : world_(world), diags_(diags), actions_(actions) {}

  std::optional<StoredPlan> decode(const JsonNode& root) {
    StoredPlan stored;
    stored.root = root.span;
    if (root.kind != JsonNode::Kind::Object) {
      error(root.span, "a plan is a JSON object, not {}", kindName(root.kind));
      return std::nullopt;
    }
    // A stored "no plan" answer has other fields; saying only that is clearer than listing them.
    if (const JsonNode* status = field(root, "status", JsonNode::Kind::String, "the plan")) {
      if (status->text == "unsat" || status->text == "unknown") {
        error(status->span, "the file records that no plan was found (`status` is `{}`), so there is no plan to read",
              status->text);
        return std::nullopt;
      }
      if (status->text != "sat") error(status->span, "`status` must be `sat`, not `{}`", shown(status->text));
    }
    // An unknown version stops the reading: its other fields may mean anything.
    if (!readVersion(root, stored.version)) return std::nullopt;
    // `optimal` and `lower_bound` are what `--optimize` claims; a check reads the steps only, but
    // the claims must be of their kinds when present.
    unknownFields(root, {"version", "status", "outline", "total_length", "optimal", "lower_bound", "steps"}, "the plan");
    if (root.member("optimal")) field(root, "optimal", JsonNode::Kind::Bool, "the plan");
    if (root.member("lower_bound")) field(root, "lower_bound", JsonNode::Kind::Integer, "the plan");
    if (const JsonNode* outline = field(root, "outline", JsonNode::Kind::String, "the plan"))
      stored.plan.outline = outline->text;
    const JsonNode* total = field(root, "total_length", JsonNode::Kind::Integer, "the plan");
    if (const JsonNode* steps = field(root, "steps", JsonNode::Kind::Array, "the plan")) {
      stored.steps = steps->span;
      for (std::size_t i = 0; i < steps->elements.size(); ++i) {
        std::vector<Span> argSpans;
        if (auto step = decodeStep(steps->elements[i], i + 1, stored.version, argSpans)) {
          stored.plan.steps.push_back(std::move(*step));
          stored.stepSpans.push_back(steps->elements[i].span);
          stored.argSpans.push_back(std::move(argSpans));
        }
      }
    }
    if (failed_) return std::nullopt;
    checkTotal(stored.plan, *total);
    if (failed_) return std::nullopt;
    return stored;
  }

 private:
  template <typename... Args>
  void error(Span span, fmt::format_string<Args...> format, Args&&... args) {
    diags_.error(DiagKind::PlanMalformed, span, format, std::forward<Args>(args)...);
    failed_ = true;
  }

  void unknownFields(const JsonNode& object, std::initializer_list<std::string_view> known, const std::string& where) {
    for (const auto& m : object.members) {
      bool found = false;
      for (auto k : known) found = found || m.key == k;
      if (found) continue;
      std::vector<std::string> names;
      for (auto k : known) names.push_back(fmt::format("`{}`", k));
      error(m.keySpan, "unknown field `{}` in {}; expected {}", shown(m.key), where, fmt::join(names, ", "));
    }
  }

  // The field of the given kind, or nothing after reporting that it is missing or of another kind.
  const JsonNode* field(const JsonNode& object, std::string_view key, JsonNode::Kind kind, const std::string& where) {
    const JsonNode* value = object.member(key);
    if (value == nullptr) {
      error(Span{object.span.file, object.span.begin, object.span.begin + 1}, "{} has no `{}` field", where, key);
      return nullptr;
    }
    if (kind == JsonNode::Kind::Integer && value->kind == JsonNode::Kind::Unsigned) {
      error(value->span, "`{}` does not fit in a 64-bit integer", key);
      return nullptr;
    }
    if (value->kind != kind) {
      error(value->span, "`{}` must be {}, not {}", key, kindName(kind), kindName(value->kind));
      return nullptr;
    }
    return value;
  }

  static std::string withArticle(std::string_view noun) {
    bool vowel = !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
    return fmt::format("{} {}", vowel ? "an" : "a", noun);
  }

  // What a name denotes when it is not of the expected kind ("a slot"), or "".
  std::string otherKind(const std::string& name) const {
    if (auto ref = world_.domain.findName(name)) return withArticle(world::entityKindName(ref->kind));
    if (world_.scene && world_.scene->findObject(name)) return withArticle("object");
    return "";
  }

  template <typename IdT>
  std::optional<IdT> resolve(const JsonNode& node, const char* kind, std::optional<IdT> found) {
    if (found) return found;
    if (std::string other = otherKind(node.text); !other.empty())
      error(node.span, "`{}` is {}, not {}", node.text, other, withArticle(kind));
    else if (std::string_view(kind) == "object")
      error(node.span, "scene `{}` has no object `{}`", world_.scene->name(), shown(node.text));
    else
      error(node.span, "domain `{}` has no {} `{}`", world_.domain.name(), kind, shown(node.text));
    return std::nullopt;
  }

  std::optional<world::ObjectId> object(const JsonNode& node) {
    if (!world_.scene) {
      error(node.span, "no scene is loaded, so the object `{}` names nothing", shown(node.text));
      return std::nullopt;
    }
    return resolve(node, "object", world_.scene->findObject(node.text));
  }
  std::optional<world::SlotId> slot(const JsonNode& node) {
    return resolve(node, "slot", world_.domain.findSlot(node.text));
  }
  std::optional<world::BaseId> base(const JsonNode& node) {
    return resolve(node, "base", world_.domain.findBase(node.text));
  }
  std::optional<world::RegionId> region(const JsonNode& node) {
    return resolve(node, "region", world_.domain.findRegion(node.text));
  }

  // Version 1 files have no `version` field; version 2 writes it first (any position reads).
  bool readVersion(const JsonNode& root, int& version) {
    if (root.member("version") == nullptr) {
      version = 1;
      return true;
    }
    const JsonNode* node = field(root, "version", JsonNode::Kind::Integer, "the plan");
    if (node == nullptr) return false;
    if (node->integer != 1 && node->integer != kPlanJsonVersion) {
      error(node->span,
            "unknown plan format version {}; this tampc reads version {} and version 1 (written without a "
            "`version` field)",
            node->integer, kPlanJsonVersion);
      return false;
    }
    version = static_cast<int>(node->integer);
    return true;
  }

  // A route's bases by name, at least one; nothing after reporting.
  std::optional<std::vector<world::BaseId>> bases(const JsonNode& array, bool allowSingle) {
    std::vector<world::BaseId> out;
    bool ok = true;
    for (const auto& element : array.elements) {
      if (element.kind != JsonNode::Kind::String) {
        error(element.span, "a route lists base names, not {}", kindName(element.kind));
        ok = false;
      } else if (auto id = base(element)) {
        out.push_back(*id);
      } else {
        ok = false;
      }
    }
    if (ok && allowSingle && out.empty()) {
      error(array.span, "a route names at least one base (one base: the empty route)");
      ok = false;
    }
    if (!ok) return std::nullopt;
    return out;
  }

  static ArgValue entityValue(world::EntityKind kind, std::uint32_t index) {
    ArgValue v;
    v.kind = ArgValue::Kind::Entity;
    v.entity = kind;
    v.number = index;
    return v;
  }

  // What a JSON value of a call's argument must be for a parameter of `sort`, for messages.
  static std::string expected(frontend::ast::Sort sort) {
    using frontend::ast::BaseSort;
    std::string what;
    switch (sort.base) {
      case BaseSort::Int: what = "an integer"; break;
      case BaseSort::Bool: what = "`true` or `false`"; break;
      case BaseSort::Path: what = "a route (an array of base names)"; break;
      default: {
        std::string noun = frontend::ast::sortName({sort.base, false});  // `Slot` -> "a slot"
        noun[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(noun[0])));
        what = fmt::format("the name of {}", withArticle(noun));
      }
    }
    return sort.optional ? what + " or `null`" : what;
  }

  // An argument of a parameter whose sort the outline gives.
  std::optional<ArgValue> argumentOfSort(const JsonNode& node, const ActionParam& param, const std::string& action) {
    using frontend::ast::BaseSort;
    using Kind = JsonNode::Kind;
    auto wrong = [&]() -> std::optional<ArgValue> {
      error(node.span, "the argument `{}` of `{}` must be {}, not {}", param.key(), action, expected(param.sort),
            kindName(node.kind));
      return std::nullopt;
    };
    if (node.kind == Kind::Null) return param.sort.optional ? std::optional<ArgValue>(ArgValue{}) : wrong();
    ArgValue v;
    switch (param.sort.base) {
      case BaseSort::Int:
        if (node.kind == Kind::Unsigned) {
          error(node.span, "the argument `{}` of `{}` does not fit in a 64-bit integer", param.key(), action);
          return std::nullopt;
        }
        if (node.kind != Kind::Integer) return wrong();
        v.kind = ArgValue::Kind::Int;
        v.number = node.integer;
        return v;
      case BaseSort::Bool:
        if (node.kind != Kind::Bool) return wrong();
        v.kind = ArgValue::Kind::Bool;
        v.number = node.integer;
        return v;
      case BaseSort::Path: {
        if (node.kind != Kind::Array) return wrong();
        auto route = bases(node, true);
        if (!route) return std::nullopt;
        v.kind = ArgValue::Kind::Route;
        v.route = std::move(*route);
        return v;
      }
      case BaseSort::Object:
        if (node.kind != Kind::String) return wrong();
        if (auto id = object(node)) return entityValue(world::EntityKind::Object, id->index);
        return std::nullopt;
      case BaseSort::Slot:
        if (node.kind != Kind::String) return wrong();
        if (auto id = slot(node)) return entityValue(world::EntityKind::Slot, id->index);
        return std::nullopt;
      case BaseSort::Base:
        if (node.kind != Kind::String) return wrong();
        if (auto id = base(node)) return entityValue(world::EntityKind::Base, id->index);
        return std::nullopt;
      case BaseSort::Region:
        if (node.kind != Kind::String) return wrong();
        if (auto id = region(node)) return entityValue(world::EntityKind::Region, id->index);
        return std::nullopt;
      case BaseSort::Area:
        if (node.kind != Kind::String) return wrong();
        if (auto id = resolve(node, "area", world_.domain.findArea(node.text))) return entityValue(world::EntityKind::Area, id->index);
        return std::nullopt;
      default: return wrong();
    }
  }

  // An argument without a known sort: the JSON type decides, and a name is looked up among the
  // entities of every kind (names are unique across kinds in a loaded world, so two hits mean a
  // world built otherwise, and no guess is made).
  std::optional<ArgValue> argumentBySearch(const JsonNode& node, const std::string& key, const std::string& action) {
    using Kind = JsonNode::Kind;
    ArgValue v;
    switch (node.kind) {
      case Kind::Null: return v;
      case Kind::Bool:
        v.kind = ArgValue::Kind::Bool;
        v.number = node.integer;
        return v;
      case Kind::Integer:
        v.kind = ArgValue::Kind::Int;
        v.number = node.integer;
        return v;
      case Kind::Unsigned:
        error(node.span, "the argument `{}` of `{}` does not fit in a 64-bit integer", shown(key), shown(action));
        return std::nullopt;
      case Kind::Array: {
        auto route = bases(node, true);
        if (!route) return std::nullopt;
        v.kind = ArgValue::Kind::Route;
        v.route = std::move(*route);
        return v;
      }
      case Kind::String: break;
      case Kind::Float:
      case Kind::Object:
        error(node.span, "the argument `{}` of `{}` must be a name, a route, an integer, a boolean or `null`, not {}",
              shown(key), shown(action), kindName(node.kind));
        return std::nullopt;
    }
    std::vector<world::EntityRef> found;
    if (auto ref = world_.domain.findName(node.text)) found.push_back(*ref);
    if (world_.scene)
      if (auto id = world_.scene->findObject(node.text)) found.push_back({world::EntityKind::Object, id->index});
    if (found.size() > 1) {
      error(node.span, "`{}` is both {} and {}; the plan cannot say which the argument `{}` of `{}` is", shown(node.text),
            withArticle(world::entityKindName(found[0].kind)), withArticle(world::entityKindName(found[1].kind)),
            shown(key), shown(action));
      return std::nullopt;
    }
    if (found.empty()) {
      error(node.span, "`{}` names no entity of domain `{}`{}", shown(node.text), world_.domain.name(),
            world_.scene ? fmt::format(" or scene `{}`", world_.scene->name()) : std::string());
      return std::nullopt;
    }
    return entityValue(found[0].kind, found[0].index);
  }

  std::optional<Step> decodeCall(const JsonNode& node, const std::string& name, const std::string& where,
                                 std::vector<Span>& argSpans) {
    unknownFields(node, {"action", "args"}, where + " (a call)");
    const JsonNode* args = field(node, "args", JsonNode::Kind::Object, where);
    if (args == nullptr) return std::nullopt;
    const ActionSignature* signature = nullptr;
    if (actions_)
      if (auto it = actions_->find(name); it != actions_->end()) signature = &it->second;
    std::vector<std::pair<std::size_t, std::pair<CallArg, Span>>> decoded;  // (parameter index, argument)
    bool ok = true;
    for (std::size_t i = 0; i < args->members.size(); ++i) {
      const auto& m = args->members[i];
      const ActionParam* param = nullptr;
      std::size_t order = SIZE_MAX;  // arguments the signature lacks keep their order, after the others
      if (signature)
        for (std::size_t p = 0; p < signature->params.size(); ++p)
          if (signature->params[p].key() == m.key) {
            param = &signature->params[p];
            order = p;
          }
      auto value = param ? argumentOfSort(m.value, *param, name) : argumentBySearch(m.value, m.key, name);
      if (!value) {
        ok = false;
        continue;
      }
      decoded.push_back({order, {CallArg{m.key, std::move(*value)}, m.value.span}});
    }
    if (!ok) return std::nullopt;
    std::stable_sort(decoded.begin(), decoded.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    CallStep call{name, {}};
    for (auto& [order, arg] : decoded) {
      call.args.push_back(std::move(arg.first));
      argSpans.push_back(arg.second);
    }
    return Step{std::move(call)};
  }

  std::optional<Step> decodeStep(const JsonNode& node, std::size_t number, int version, std::vector<Span>& argSpans) {
    std::string where = fmt::format("step {}", number);
    if (node.kind != JsonNode::Kind::Object) {
      error(node.span, "{} must be an object, not {}", where, kindName(node.kind));
      return std::nullopt;
    }
    const JsonNode* action = field(node, "action", JsonNode::Kind::String, where);
    if (action == nullptr) return std::nullopt;
    const std::string& name = action->text;
    if (const JsonNode* args = node.member("args")) {
      if (version < 2) {
        error(args->span, "{} is a call of `{}` with `args`, which needs a plan of version {} (`\"version\": {}`)",
              where, shown(name), kPlanJsonVersion, kPlanJsonVersion);
        return std::nullopt;
      }
      return decodeCall(node, name, where, argSpans);
    }
    if (name == "move") {
      unknownFields(node, {"action", "route", "length"}, where + " (a move)");
      const JsonNode* route = field(node, "route", JsonNode::Kind::Array, where);
      const JsonNode* length = field(node, "length", JsonNode::Kind::Integer, where);
      if (route == nullptr) return std::nullopt;
      auto ids = bases(*route, false);
      if (!ids || length == nullptr) return std::nullopt;
      return Step{MoveStep{std::move(*ids), length->integer}};
    }
    if (name == "pickup" || name == "place") {
      unknownFields(node, {"action", "object", "slot"}, where + " (a " + name + ")");
      const JsonNode* objectNode = field(node, "object", JsonNode::Kind::String, where);
      const JsonNode* slotNode = field(node, "slot", JsonNode::Kind::String, where);
      auto o = objectNode ? object(*objectNode) : std::nullopt;
      auto s = slotNode ? slot(*slotNode) : std::nullopt;
      if (!o || !s) return std::nullopt;
      world::ObjectId objectId = o.value();
      world::SlotId slotId = s.value();
      if (name == "pickup") return Step{PickupStep{objectId, slotId}};
      return Step{PlaceStep{objectId, slotId}};
    }
    if (name == "run") {
      unknownFields(node, {"action", "region"}, where + " (a run)");
      const JsonNode* regionNode = field(node, "region", JsonNode::Kind::String, where);
      auto r = regionNode ? region(*regionNode) : std::nullopt;
      if (!r) return std::nullopt;
      return Step{RunStep{*r}};
    }
    if (version < 2)
      error(action->span, "unknown action `{}`; expected `move`, `pickup`, `place` or `run`", shown(name));
    else
      error(action->span,
            "{} has no `args`, which only `move`, `pickup`, `place` and `run` may omit; a call of `{}` lists its "
            "arguments in `args`",
            where, shown(name));
    return std::nullopt;
  }

  // total_length is redundant; a stored plan whose total disagrees with its moves was edited
  // by hand or written by a broken tool, and either way cannot be trusted.
  void checkTotal(const Plan& plan, const JsonNode& total) {
    std::int64_t sum = 0;
    for (const auto& step : plan.steps) {
      const auto* move = std::get_if<MoveStep>(&step.action);
      if (move != nullptr && __builtin_add_overflow(sum, move->length, &sum)) {
        error(total.span, "the move lengths add up to more than a 64-bit integer holds");
        return;
      }
    }
    if (sum != total.integer)
      error(total.span, "`total_length` is {}, but the move lengths add up to {}", total.integer, sum);
  }

  const world::World& world_;
  frontend::Diagnostics& diags_;
  const ActionSignatures* actions_;
  bool failed_ = false;
};

}  // namespace

std::optional<StoredPlan> readPlanJson(frontend::FileId file, const frontend::SourceManager& sources,
                                       const world::World& world, frontend::Diagnostics& diags,
                                       const ActionSignatures* actions) {
  const std::string& text = sources.file(file).text();
  TreeBuilder builder(file, text, diags);
  CountingIterator first(text.data(), &builder.consumed);
  CountingIterator last(text.data() + text.size(), &builder.consumed);
  bool parsed = nlohmann::json::sax_parse(first, last, &builder);
  if (!parsed || !builder.root) return std::nullopt;
  return Decoder(world, diags, actions).decode(*builder.root);
}

}  // namespace tampc::runtime
