// tampc: argument handling only. Each subcommand's work lives in cmd_<name>.cpp.
#include <pthread.h>

#include <csignal>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "wp/limits.h"

namespace tampc::cli {
namespace {

struct Command {
  std::string name;
  std::string synopsis;
  std::vector<OptionSpec> options;
  int (*run)(const Args&);
};

const OptionSpec kInclude{"include", true, true, "search DIR for imports", "I", "DIR"};
const OptionSpec kDomain{"domain", true, false, "domain file (thesis .txt or our syntax)", "", "FILE"};
const OptionSpec kScene{"scene", true, false, "scene file (thesis .txt or our syntax)", "", "FILE"};
const OptionSpec kOutput{"output", true, false, "write the result to FILE", "o", "FILE"};

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"plan", "tampc OUTLINE.tp --domain D --scene S [options]",
       {kInclude, kDomain, kScene, kOutput,
        {"bind", true, true, "bind an outline parameter", "", "NAME=ENTITY|NAME=INT"},
        {"max-length", true, false, "bind the outline parameter `max_length`", "", "N"},
        {"strategy", true, false, "incremental (the default) or global (the whole outline as one Z3 query)", ""},
        {"optimize", true, false, "length: the plan of least total travel, proved (docs/planner.md)", ""},
        {"max-backtracks", true, false, "give up after N backtracks (default: unlimited)", "", "N"},
        {"emit", true, false, "text (default), json or html (the viewer, docs/viewer.md)", ""},
        {"timeout", true, false, "solver timeout in seconds", "", "SEC"},
        {"ground-memory", true, false, "memory budget of one query's grounded formula in MB (default 1024)", "", "MB"},
        {"stats", false, false, "print search statistics (queries, backtracks, nogoods, time) to stderr", ""},
        {"quiet", false, false, "no progress on stderr (the line a run past a second shows on a terminal, each better plan of `--optimize`)", ""}},
       runPlan},
      {"parse", "tampc parse FILE... [--dump-ast]",
       {kInclude, {"dump-ast", false, false, "print the AST with source spans", ""}},
       runParse},
      {"world", "tampc world --domain D [--scene S] [--emit text|json|tp|svg|html]",
       {kDomain, kScene, kOutput, {"emit", true, false, "text (default), json, tp, svg or html", ""}},
       runWorld},
      {"wp", "tampc wp FILE.tp [--check] [--steps] [--format text|unicode|latex|smt2] [--standalone]\n"
             "       tampc wp --stmt STMTS --post EXPR [--decl 'x: Int, ...']",
       {kInclude, kOutput,
        {"check", false, false, "have Z3 decide every obligation", ""},
        {"steps", false, false, "show the derivation rule by rule", ""},
        {"format", true, false, "text (default), unicode, latex or smt2", ""},
        {"standalone", false, false, "with --format latex: a whole document for pdflatex", ""},
        {"stmt", true, false, "statements to transform instead of a file", "", "STMTS"},
        {"post", true, false, "the postcondition for --stmt", "", "EXPR"},
        {"decl", true, false, "declarations for --stmt, e.g. 'x: Int, b: Bool, a: Int -> Int'", "", "DECLS"},
        {"timeout", true, false, "solver timeout in seconds", "", "SEC"},
        {"form", true, false, "programs' obligations: auto (default), expanded or passive", ""}},
       runWp},
      {"check", "tampc check PLAN.json [OUTLINE.tp] --domain D --scene S [--bind NAME=VALUE ...] [--max-length N]\n"
                "       [--machine R] [--storage R]",
       {kInclude, kDomain, kScene,
        {"bind", true, true, "bind an outline parameter (with OUTLINE.tp)", "", "NAME=ENTITY|NAME=INT"},
        {"max-length", true, false, "without an outline: the bound the travel must stay under; with one: binds `max_length`", "", "N"},
        {"machine", true, false, "without an outline: the region whose `run` processes objects (default masina_za_obradu)", "", "REGION"},
        {"storage", true, false, "without an outline: the region where processed objects must end (default skladiste)", "", "REGION"}},
       runCheck},
      {"serve", "tampc serve [--port N] [--root DIR] [--timeout SEC]",
       {{"port", true, false, "listen on 127.0.0.1:N (default 8080; 0 picks a free port)", "", "N"},
        {"root", true, false, "serve the outlines and worlds under DIR (default: the current folder)", "", "DIR"},
        {"timeout", true, false, "time limit of each plan request in seconds (default 30)", "", "SEC"}},
       runServe},
  };
  return table;
}

void printHelp(std::ostream& out) {
  out << "tampc " << TAMPC_VERSION << " - plan outlines with holes, filled by Z3\n\nusage:\n";
  for (const auto& command : commands()) {
    out << "  " << command.synopsis << "\n";
    for (const auto& option : command.options) {
      std::string flag = "--" + option.name + (option.takesValue ? " " + option.valueName : "");
      if (!option.shortName.empty()) flag = "-" + option.shortName + ", " + flag;
      out << "      " << flag << std::string(flag.size() < 32 ? 32 - flag.size() : 1, ' ')
          << option.help << "\n";
    }
  }
  out << "\nexit codes: 0 ok, 1 no plan or an obligation fails, 2 bad usage or input,\n"
         "            3 solver unknown or timeout, 4 internal error\n";
}

int run(const std::vector<std::string>& argv) {
  if (argv.size() < 2) {
    std::cerr << "tampc: error: no command or outline given; see `tampc --help` [E0601]\n";
    return kExitBadInput;
  }
  const std::string& first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") {
    printHelp(std::cout);
    return kExitOk;
  }
  if (first == "--version") {
    std::cout << "tampc " << TAMPC_VERSION << "\n";
    return kExitOk;
  }
  const Command* command = nullptr;
  for (const auto& candidate : commands())
    if (candidate.name == first && candidate.name != "plan") command = &candidate;
  // `tampc OUTLINE.tp ...` plans; an explicit `tampc plan OUTLINE.tp` works too.
  std::size_t firstArg = 2;
  if (command == nullptr) {
    command = &commands().front();
    firstArg = first == "plan" ? 2 : 1;
    if (first.size() > 1 && first[0] == '-') {
      std::cerr << "tampc: error: unknown option `" << first << "`; see `tampc --help` [E0601]\n";
      return kExitBadInput;
    }
  }
  for (std::size_t i = firstArg; i < argv.size(); ++i) {
    if (argv[i] == "--help" || argv[i] == "-h") {
      std::cout << "usage: " << command->synopsis << "\n";
      return kExitOk;
    }
  }
  std::string error;
  auto args = parseArgs(argv, firstArg, command->options, error);
  if (!args) {
    std::cerr << "tampc: error: " << error << "; usage: " << command->synopsis << " [E0601]\n";
    return kExitBadInput;
  }
  args->command = command->name;
  return command->run(*args);
}

}  // namespace

std::string bundledRoot() {
  if (const char* home = std::getenv("TAMPC_HOME"); home != nullptr && *home != '\0') return home;
  return TAMPC_SOURCE_ROOT;
}

}  // namespace tampc::cli

namespace {

struct Invocation {
  int argc;
  char** argv;
  int exitCode = tampc::cli::kExitInternal;
};

void* runCommand(void* data) {
  auto& call = *static_cast<Invocation*>(data);
  sigset_t stop;  // main() blocked them while it created this thread
  sigemptyset(&stop);
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&stop, s);
  pthread_sigmask(SIG_UNBLOCK, &stop, nullptr);
  // Any exception escaping a phase is a bug in tampc, not in the input: say so and exit 4
  // rather than letting the runtime abort.
  try {
    call.exitCode = tampc::cli::run(std::vector<std::string>(call.argv, call.argv + call.argc));
  } catch (const std::bad_alloc&) {
    std::cerr << "tampc: internal error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "tampc: internal error: " << e.what() << "\n";
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit a write fails with EFBIG instead of killing the process, so the
  // command can say what it could not write (output.cpp keeps the earlier file).
  std::signal(SIGXFSZ, SIG_IGN);
  // The passes over terms recurse on their depth, which wp bounds by kMaxTermDepth; the stack
  // that bound needs (wp/limits.h) is more than a main thread's 8 MB, so the command runs on a
  // thread of its own. The pages are only touched as deep as a run really goes.
  Invocation call{argc, argv};
  pthread_attr_t attr;
  pthread_t thread;
  // The main thread only waits, so it never takes a stop signal: with them blocked here, SIGINT
  // and SIGTERM reach the command's thread (the default: the process ends) or, for `tampc
  // serve`, the thread it waits for them on (cmd_serve.cpp).
  sigset_t stop, previous;
  sigemptyset(&stop);
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&stop, s);
  pthread_sigmask(SIG_BLOCK, &stop, &previous);
  if (pthread_attr_init(&attr) == 0 && pthread_attr_setstacksize(&attr, tampc::wp::kStackBytes) == 0 &&
      pthread_create(&thread, &attr, runCommand, &call) == 0) {
    pthread_join(thread, nullptr);
  } else {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    runCommand(&call);  // no thread (an address-space limit): the depth limit still holds, with less margin
  }
  return call.exitCode;
}
