// `tampc serve [--port N] [--root DIR] [--timeout SEC]`: the viewer as a local application
// (docs/viewer.md, "tampc serve"). The page (serve.html) lists the outlines and worlds under the
// root, plans, checks and derives wp through the JSON API below, and shows each plan in the
// viewer page (`--emit html`).
//
//   GET  /                  the application page
//   GET  /api/files         {"outlines": [...], "worlds": [...]}: .tp/.txt files under the root
//   GET  /api/file?path=P   the text of P
//   POST /api/plan          {"outline", "domain", "scene", "binds": ["k=v"], "max_length", "text"?}
//   POST /api/check         {"path", "text"?}: the diagnostics of `tampc parse`
//   POST /api/wp            {"path", "text"?, "check": bool}: the output of `tampc wp`
//
// Safe by construction: the socket is bound to 127.0.0.1 only and requests must name it as
// their Host (a page elsewhere cannot reach the server through DNS rebinding); a path is
// relative, has no `..`, and its real path (symlinks resolved) lies under the root's real path,
// else 403; bodies are at most kMaxBody bytes (413); every plan, check and wp runs in a child
// process with the request's time limit and a memory limit (subprocess.h), at most
// `hardware_concurrency` at once, so a long plan never blocks the page or another request;
// malformed requests get 400 with a message. SIGINT or SIGTERM stops the server cleanly.
//
// This file is the module tampc_serve (src/cli/CMakeLists.txt), loaded by `tampc serve` only
// (cmd_serve.cpp says why); its references to the rest of tampc resolve against the executable.
#include <pthread.h>
#include <signal.h>

#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

// cpp-httplib is large; only this file includes it.
#include <httplib.h>

#include "cli/commands.h"
#include "cli/serve_page.h"
#include "cli/subprocess.h"

namespace tampc::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr std::size_t kMaxBody = 1 << 20;     // an outline is a few kilobytes
constexpr std::size_t kMaxListed = 2000;       // files offered by /api/files
constexpr double kDefaultTimeout = 30;

struct HttpError {
  int status;
  std::string message;
};

// At most this many children at once; the others wait their turn (the page shows "planning").
class Slots {
 public:
  explicit Slots(unsigned n) : free_(n) {}
  void acquire() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [&] { return free_ > 0; });
    --free_;
  }
  void release() {
    std::lock_guard lock(mutex_);
    ++free_;
    ready_.notify_one();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  unsigned free_;
};

class Server {
 public:
  Server(fs::path root, double timeout) : root_(std::move(root)), timeout_(timeout),
        slots_(std::max(2u, std::thread::hardware_concurrency())) {}

  // A path named by the page, as a path under the root. Throws HttpError 403 otherwise.
  fs::path resolve(const std::string& given) const {
    if (given.empty()) throw HttpError{400, "no path given"};
    fs::path p(given);
    if (p.is_absolute()) throw HttpError{403, "`" + given + "`: absolute paths are refused; name a file under the root"};
    for (const auto& part : p)
      if (part == "..") throw HttpError{403, "`" + given + "`: `..` is refused; name a file under the root"};
    std::error_code ec;
    fs::path real = fs::weakly_canonical(root_ / p, ec);
    if (ec) throw HttpError{404, "`" + given + "` cannot be resolved"};
    auto [rootEnd, _] = std::mismatch(root_.begin(), root_.end(), real.begin(), real.end());
    if (rootEnd != root_.end()) throw HttpError{403, "`" + given + "` leads outside the root (a symbolic link)"};
    if (!fs::is_regular_file(real, ec)) throw HttpError{404, "`" + given + "` is not a file under the root"};
    return real;
  }

  Json files() const {
    Json outlines = Json::array(), worlds = Json::array();
    std::error_code ec;
    std::size_t seen = 0;
    for (auto it = fs::recursive_directory_iterator(root_, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator() && seen < kMaxListed; it.increment(ec)) {
      if (ec) break;
      std::string name = it->path().filename().string();
      if (it->is_directory(ec) && (name.starts_with(".") || name.starts_with("build") || name == "node_modules")) {
        it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
      std::string ext = it->path().extension().string();
      if (ext != ".tp" && ext != ".txt") continue;
      ++seen;
      std::string rel = fs::relative(it->path(), root_).generic_string();
      std::string head = readHead(it->path());
      bool outline = ext == ".tp" && (head.find("outline ") != std::string::npos || head.find("program ") != std::string::npos);
      bool world = ext == ".txt" || head.find("domain ") != std::string::npos || head.find("scene ") != std::string::npos;
      if (outline) outlines.push_back(rel);
      if (world && !outline) worlds.push_back(rel);
    }
    std::sort(outlines.begin(), outlines.end());
    std::sort(worlds.begin(), worlds.end());
    return {{"outlines", outlines}, {"worlds", worlds}};
  }

  std::string fileText(const std::string& given) const {
    fs::path p = resolve(given);
    std::error_code ec;
    if (fs::file_size(p, ec) > kMaxBody) throw HttpError{413, "`" + given + "` is larger than 1 MiB"};
    std::ifstream in(p, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  // Runs `tampc args...` for a request. When the page sent edited text for `path`, it is
  // written to a private temporary file and the child reads that instead (imports still resolve
  // beside the original); the temporary name is replaced by `path` in everything it prints.
  Json runTool(const std::vector<std::string>& before, const std::vector<std::string>& after, const Json& request,
               const std::string& pathKey) {
    std::string given = request.value(pathKey, std::string());
    fs::path real = resolve(given);
    std::optional<fs::path> scratch;
    if (request.contains("text")) {
      if (!request["text"].is_string()) throw HttpError{400, "`text` must be a string"};
      std::string tmpl = (fs::temp_directory_path() / "tampc-serve-XXXXXX").string();
      if (mkdtemp(tmpl.data()) == nullptr) throw HttpError{500, "cannot create a temporary folder"};
      scratch = fs::path(tmpl);
      fs::path file = *scratch / real.filename();
      std::ofstream(file, std::ios::binary) << request["text"].get<std::string>();
    }
    std::vector<std::string> args = before;
    args.push_back(scratch ? (*scratch / real.filename()).string() : real.string());
    args.insert(args.end(), after.begin(), after.end());
    if (scratch) args.insert(args.end(), {"-I", real.parent_path().string()});
    slots_.acquire();
    ChildResult child = runSelf(args, root_.string(), ChildLimits{timeout_ + 5});
    slots_.release();
    std::string shown = scratch ? (*scratch / real.filename()).string() : real.string();
    auto tidy = [&](std::string text) {
      for (const auto& from : {shown, root_.string() + "/"}) {
        std::string to = from == shown ? given : "";
        for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size()) text.replace(at, from.size(), to);
      }
      return text;
    };
    if (scratch) fs::remove_all(*scratch);
    Json out = {{"exit", child.exitCode}, {"seconds", child.seconds}, {"stdout", tidy(child.out)},
                {"stderr", tidy(child.err)}};
    if (child.timedOut) out["stderr"] = "tampc: the request took longer than " + std::to_string(int(timeout_)) + " s and was stopped";
    if (child.tooMuchOutput) out["stderr"] = "tampc: the answer is too large to send";
    return out;
  }

  Json plan(const Json& request) {
    std::vector<std::string> args{"--domain", resolve(request.value("domain", "")).string()};
    std::string scene = request.value("scene", "");
    if (!scene.empty()) args.insert(args.end(), {"--scene", resolve(scene).string()});
    if (request.contains("binds")) {
      if (!request["binds"].is_array()) throw HttpError{400, "`binds` must be a list of `name=value` strings"};
      for (const auto& b : request["binds"]) {
        if (!b.is_string()) throw HttpError{400, "`binds` must be a list of `name=value` strings"};
        args.insert(args.end(), {"--bind", b.get<std::string>()});
      }
    }
    if (request.contains("max_length") && !request["max_length"].is_null())
      args.insert(args.end(), {"--max-length", request["max_length"].is_string() ? request["max_length"].get<std::string>()
                                                                              : request["max_length"].dump()});
    args.insert(args.end(), {"--emit", "html", "--timeout", std::to_string(timeout_)});
    return runTool({}, args, request, "outline");
  }

  Json check(const Json& request) { return runTool({"parse"}, {}, request, "path"); }

  Json wp(const Json& request) {
    std::vector<std::string> args{"--timeout", std::to_string(std::min(timeout_, 10.0))};
    if (request.value("check", false)) args.push_back("--check");
    return runTool({"wp"}, args, request, "path");
  }

 private:
  static std::string readHead(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    return head;
  }

  fs::path root_;
  double timeout_;
  Slots slots_;
};

void reply(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

template <typename F>
void guarded(const httplib::Request& req, httplib::Response& res, int port, F&& handler) {
  try {
    std::string host = req.get_header_value("Host");
    if (host != "127.0.0.1:" + std::to_string(port) && host != "localhost:" + std::to_string(port))
      throw HttpError{403, "requests must be addressed to 127.0.0.1:" + std::to_string(port)};
    handler();
  } catch (const HttpError& e) {
    reply(res, e.status, {{"error", e.message}});
  } catch (const Json::exception& e) {
    reply(res, 400, {{"error", std::string("malformed JSON request: ") + e.what()}});
  } catch (const std::exception& e) {
    reply(res, 500, {{"error", std::string("internal error: ") + e.what()}});
  }
}

Json body(const httplib::Request& req) {
  Json j = Json::parse(req.body);
  if (!j.is_object()) throw HttpError{400, "the request body must be a JSON object"};
  return j;
}

}  // namespace

}  // namespace tampc::cli

// The module's entry point (cmd_serve.cpp looks it up by this name).
extern "C" int tampc_serve_main(const tampc::cli::Args& args) {
  using namespace tampc::cli;
  if (!args.positional.empty()) {
    std::cerr << "tampc: error: `serve` takes no file arguments; give the folder with `--root` [E0601]\n";
    return kExitBadInput;
  }
  int port = 8080;
  if (auto text = args.value("port")) {
    char* end = nullptr;
    long value = std::strtol(text->c_str(), &end, 10);
    if (text->empty() || *end != '\0' || value < 0 || value > 65535) {
      std::cerr << "tampc: error: `--port " << *text << "` is not a port number (0 to 65535; 0 picks a free one) [E0601]\n";
      return kExitBadInput;
    }
    port = int(value);
  }
  std::optional<double> timeout;
  std::string timeoutError;
  if (!secondsOption(args, "timeout", timeout, timeoutError)) {
    std::cerr << "tampc: error: " << timeoutError << " [E0601]\n";
    return kExitBadInput;
  }
  std::error_code ec;
  fs::path root = fs::canonical(args.value("root").value_or("."), ec);
  if (ec || !fs::is_directory(root)) {
    std::cerr << "tampc: error: `--root " << args.value("root").value_or(".") << "` is not a folder [E0601]\n";
    return kExitBadInput;
  }

  // Signals go to one waiting thread, which stops the server; the others never see them.
  sigset_t stopSignals;
  sigemptyset(&stopSignals);
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&stopSignals, s);
  pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a page closed mid-answer is an error on that socket, not a crash

  Server server(root, timeout.value_or(kDefaultTimeout));
  httplib::Server http;
  http.set_payload_max_length(kMaxBody);
  http.set_read_timeout(10);
  http.set_write_timeout(10);
  int bound = port == 0 ? http.bind_to_any_port("127.0.0.1") : (http.bind_to_port("127.0.0.1", port) ? port : -1);
  if (bound < 0) {
    std::cerr << "tampc: error: cannot listen on 127.0.0.1:" << port << " (in use?) [E0601]\n";
    return kExitBadInput;
  }
  http.Get("/", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, bound, [&] { res.set_content(kServePage, "text/html; charset=utf-8"); });
  });
  http.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
  http.Get("/api/files", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, bound, [&] { reply(res, 200, server.files()); });
  });
  http.Get("/api/file", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, bound, [&] { res.set_content(server.fileText(req.get_param_value("path")), "text/plain; charset=utf-8"); });
  });
  http.Post("/api/plan", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, bound, [&] { reply(res, 200, server.plan(body(req))); });
  });
  http.Post("/api/check", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, bound, [&] { reply(res, 200, server.check(body(req))); });
  });
  http.Post("/api/wp", [&](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, bound, [&] { reply(res, 200, server.wp(body(req))); });
  });
  http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) reply(res, res.status, {{"error", "HTTP " + std::to_string(res.status)}});
  });

  std::thread watcher([&] {
    int received = 0;
    sigwait(&stopSignals, &received);
    killChildren();
    http.stop();
  });
  std::cout << "tampc: serving " << root.string() << " on http://127.0.0.1:" << bound << "/ (Ctrl-C stops)" << std::endl;
  bool ok = http.listen_after_bind();
  pthread_kill(watcher.native_handle(), SIGUSR1);  // ends the watcher if listening ended otherwise
  watcher.join();
  std::cout << "tampc: stopped" << std::endl;
  return ok ? kExitOk : kExitBadInput;
}
