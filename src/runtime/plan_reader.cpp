#include "runtime/plan_reader.h"

#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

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
  std::int64_t integer = 0;  // Integer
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

// Plans nest four levels deep; the limit keeps the tree (and its recursive destructor) shallow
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
  bool boolean(bool b) { return value(leaf(JsonNode::Kind::Bool, b ? 4 : 5)); }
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
  Decoder(const world::World& world, frontend::Diagnostics& diags) : world_(world), diags_(diags) {}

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
    unknownFields(root, {"status", "outline", "total_length", "steps"}, "the plan");
    if (const JsonNode* outline = field(root, "outline", JsonNode::Kind::String, "the plan"))
      stored.plan.outline = outline->text;
    const JsonNode* total = field(root, "total_length", JsonNode::Kind::Integer, "the plan");
    if (const JsonNode* steps = field(root, "steps", JsonNode::Kind::Array, "the plan")) {
      stored.steps = steps->span;
      for (std::size_t i = 0; i < steps->elements.size(); ++i) {
        if (auto step = decodeStep(steps->elements[i], i + 1)) {
          stored.plan.steps.push_back(std::move(*step));
          stored.stepSpans.push_back(steps->elements[i].span);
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

  std::optional<Step> decodeStep(const JsonNode& node, std::size_t number) {
    std::string where = fmt::format("step {}", number);
    if (node.kind != JsonNode::Kind::Object) {
      error(node.span, "{} must be an object, not {}", where, kindName(node.kind));
      return std::nullopt;
    }
    const JsonNode* action = field(node, "action", JsonNode::Kind::String, where);
    if (action == nullptr) return std::nullopt;
    const std::string& name = action->text;
    if (name == "move") {
      unknownFields(node, {"action", "route", "length"}, where + " (a move)");
      const JsonNode* route = field(node, "route", JsonNode::Kind::Array, where);
      const JsonNode* length = field(node, "length", JsonNode::Kind::Integer, where);
      if (route == nullptr) return std::nullopt;
      MoveStep move;
      bool ok = length != nullptr;
      for (const auto& element : route->elements) {
        if (element.kind != JsonNode::Kind::String) {
          error(element.span, "a route lists base names, not {}", kindName(element.kind));
          ok = false;
        } else if (auto id = base(element)) {
          move.route.push_back(*id);
        } else {
          ok = false;
        }
      }
      if (!ok) return std::nullopt;
      move.length = length->integer;
      return Step{move};
    }
    if (name == "pickup" || name == "place") {
      unknownFields(node, {"action", "object", "slot"}, where + " (a " + name + ")");
      const JsonNode* objectNode = field(node, "object", JsonNode::Kind::String, where);
      const JsonNode* slotNode = field(node, "slot", JsonNode::Kind::String, where);
      auto o = objectNode ? object(*objectNode) : std::nullopt;
      auto s = slotNode ? slot(*slotNode) : std::nullopt;
      if (!o || !s) return std::nullopt;
      if (name == "pickup") return Step{PickupStep{*o, *s}};
      return Step{PlaceStep{*o, *s}};
    }
    if (name == "run") {
      unknownFields(node, {"action", "region"}, where + " (a run)");
      const JsonNode* regionNode = field(node, "region", JsonNode::Kind::String, where);
      auto r = regionNode ? region(*regionNode) : std::nullopt;
      if (!r) return std::nullopt;
      return Step{RunStep{*r}};
    }
    error(action->span, "unknown action `{}`; expected `move`, `pickup`, `place` or `run`", shown(name));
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
  bool failed_ = false;
};

}  // namespace

std::optional<StoredPlan> readPlanJson(frontend::FileId file, const frontend::SourceManager& sources,
                                       const world::World& world, frontend::Diagnostics& diags) {
  const std::string& text = sources.file(file).text();
  TreeBuilder builder(file, text, diags);
  CountingIterator first(text.data(), &builder.consumed);
  CountingIterator last(text.data() + text.size(), &builder.consumed);
  bool parsed = nlohmann::json::sax_parse(first, last, &builder);
  if (!parsed || !builder.root) return std::nullopt;
  return Decoder(world, diags).decode(*builder.root);
}

}  // namespace tampc::runtime
