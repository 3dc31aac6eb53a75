#pragma once
// The program cursor: walks an outline's statement tree (unroll.h) on a concrete state and
// yields one *segment* at a time, the guarded commands the search solves as one query.
//
// Expects: the OutlineProgram, the state each step is taken on, and a solver for the exit test of
// `while exists`. Guarantees:
//   - a Cursor is a value: copying it saves the walk (the search keeps one before and one after
//     each segment), and `next` on two equal cursors over equal states yields equal segments;
//   - every segment has a Position, a value that names where it is in the unrolled program
//     (frames and iteration numbers); hole instances are numbered by first-seen position, so the
//     same position always gives the same hole names;
//   - `next` answers a segment, the end of the program, or "undecided" with a reason (a `while`
//     whose test the solver cannot decide, or one past its iteration limit), never an exception.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "frontend/source.h"
#include "runtime/block_facts.h"
#include "runtime/query.h"
#include "runtime/state.h"
#include "runtime/unroll.h"
#include "smt/solver.h"

namespace tampc::runtime {

// Where a segment is in the unrolled program: the cursor's frames, each with its index (the
// next node of a block or item of a piece) or its iteration count (a loop).
class Position {
 public:
  enum class Step : std::uint8_t { Block, Items, Foreach, While, End, Final };
  void push(Step step, std::size_t index) { parts_.push_back(Part{step, static_cast<std::uint32_t>(index)}); }
  // The position with every loop's iteration count dropped: the same place in any iteration.
  Position withoutIterations() const;
  static Position end();    // a foreach iteration without steps, after the program's end
  static Position final();  // the segment that only checks `require final`
  bool operator==(const Position& other) const = default;
  std::size_t hash() const;

 private:
  struct Part {
    Step step;
    std::uint32_t index;
    bool operator==(const Part& other) const = default;
  };
  std::vector<Part> parts_;
};

struct PositionHash {
  std::size_t operator()(const Position& p) const { return p.hash(); }
};

struct Segment {
  wp::gcl::Block block;              // prologue + body, renamed for its instance
  std::vector<AssertSite> sites;
  std::vector<wp::NameSort> holes;   // introduced here, renamed
  Position position;
  std::string where;                 // for messages
  std::optional<std::uint64_t> iteration;
  bool structural = false;           // reached through a decision that read the state
  bool final = false;                // carries `require final`
  const ForeachNode* loop = nullptr; // the innermost foreach around it
  std::size_t loopIteration = 0;     // of `loop`, from 1
  std::size_t loopIterations = 0;    // elements of `loop`
};

class Cursor {
 public:
  // The walk's own state; only ProgramWalker reads or changes it.
  struct Item {
    wp::gcl::Block block;  // a segment body (renamed)
    const HandlerProgram* handler = nullptr;
    Renaming handlerEnv;
  };
  struct Frame {
    enum class Kind { Block, Items, Foreach, While };
    Kind kind = Kind::Block;
    const ProgramBlock* block = nullptr;
    std::shared_ptr<const std::vector<Item>> items;
    const ForeachNode* foreach = nullptr;
    const WhileNode* loop = nullptr;
    std::size_t index = 0;      // next node / item
    std::size_t total = 0;      // Foreach: elements
    std::size_t iteration = 0;  // Foreach/While: iterations started
    // Shared: a search keeps a cursor per segment on its stack, and frames are never changed
    // once entered.
    std::shared_ptr<const Renaming> env;
    std::string where;          // description of the innermost loop iteration
    std::optional<std::uint64_t> iterationNumber;
  };

 private:
  friend class ProgramWalker;
  std::vector<Frame> frames_;
  wp::gcl::Block prologue_;  // a foreach iteration's element choice, for the next segment
};

// What `ProgramWalker::next` found.
struct Advance {
  enum class Kind { Segment, End, Undecided };
  Kind kind = Kind::End;
  Segment segment;     // Segment
  std::string reason;  // Undecided
};

class ProgramWalker {
 public:
  ProgramWalker(const OutlineProgram& program, const QueryBuilder& queries, smt::Solver& solver,
                const frontend::SourceManager& sources, std::size_t whileLimit)
      : program_(program), queries_(queries), solver_(solver), sources_(sources), whileLimit_(whileLimit) {}

  const OutlineProgram& program() const { return program_; }
  // A cursor at the start of the outline's body.
  Cursor start() const;
  Advance next(Cursor& cursor, const State& state);
  // Whether nothing can follow the segment the cursor just produced.
  bool isLast(const Cursor& cursor) const;
  // Appends `require final` to the segment, as the assert that ends the outline.
  void appendFinal(Segment& segment) const;

 private:
  void enterBlock(Cursor& cursor, const ProgramBlock& block, Renaming env, std::string where,
                  std::optional<std::uint64_t> iteration) const;
  void enterSteps(Cursor& cursor, const StepsNode& steps, const Cursor::Frame& parent);
  void enterNode(Cursor& cursor, const State& state, bool& structural);
  void startIteration(Cursor& cursor, Cursor::Frame& top);
  std::optional<std::string> continueWhile(Cursor& cursor, const State& state);
  Position positionOf(const Cursor& cursor) const;
  std::string holeSuffix(const Position& position);

  const OutlineProgram& program_;
  const QueryBuilder& queries_;
  smt::Solver& solver_;
  const frontend::SourceManager& sources_;
  std::size_t whileLimit_;
  std::unordered_map<Position, std::size_t, PositionHash> ids_;  // hole instance numbers
};

// The elements of a loop whose set depends on no state (`staticSet`), on `state`.
std::vector<smt::Value> loopElements(const ForeachNode& loop, const QueryBuilder& queries, const State& state);

}  // namespace tampc::runtime
