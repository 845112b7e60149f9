// `tumblerig serve`: the operator panel. A local web server (cpp-httplib) with one page, live
// progress by server-sent events, and Start/Stop for the very run `tumblerig run` makes
// (screen_fixture, app/commands.hpp). One run at a time; Stop sets SIGINT's abort flag.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <iostream>
#include <mutex>
#include <optional>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "app/commands.hpp"
#include "app/panel_page.hpp"
#include "app/panel_yield.hpp"
#include "app/serials.hpp"
#include "config/input_file.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "sequencer/abort_signal.hpp"

// Last: <httplib.h> brings <resolv.h>, whose `_res` macro would rename Eigen's parameters.
#include <httplib.h>

namespace tr::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kLastRuns = 10;
const char* const kRunsDir = "runs";  // screen_fixture's default run folders, relative to the working folder

// No network: the page and the reports it links may load nothing from elsewhere.
const char* const kPolicy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

// The run the panel is making or made last, as the page's live view needs it.
struct Live {
  std::mutex m;
  std::condition_variable changed;
  uint64_t seq = 0;           // bumped on every change: the event stream sends when it moves
  std::string phase = "idle";  // idle | running | finished
  std::string run;            // the run folder's name under runs/
  std::optional<sequencer::StopProgress> stop;
  bool running = false;
  bool closing = false;  // the panel is shutting down: event streams end
  std::thread worker;

  json to_json() const {
    json j{{"seq", seq}, {"phase", phase}, {"run", run}};
    if (stop)
      j["stop"] = {{"segment", std::string(1, stop->segment)}, {"index", stop->index}, {"count", stop->count},
                   {"angle_deg", stop->angle_deg}, {"done", stop->done}, {"total", stop->total},
                   {"eta_s", stop->eta_s}};
    return j;
  }
};

bool is_run_folder_name(const std::string& s) {
  static const std::regex kName("[A-Za-z0-9_][A-Za-z0-9._-]{0,127}");
  return std::regex_match(s, kName);
}

PanelRun read_run(const fs::path& folder) {
  PanelRun r;
  r.folder = folder.filename().string();
  std::error_code ec;
  r.has_report_html = fs::is_regular_file(fs::symlink_status(folder / "report.html", ec));
  try {
    if (fs::is_regular_file(fs::symlink_status(folder / "report.json", ec)))
      r.report = json::parse(config::read_input_file((folder / "report.json").string(), 64u << 20));
  } catch (const std::exception&) {
    r.report = nullptr;
  }
  return r;
}

// The newest run folders first (their names begin with the start time).
std::vector<PanelRun> last_runs() {
  std::vector<fs::path> folders;
  std::error_code ec;
  for (fs::directory_iterator it(kRunsDir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory() && !it->is_symlink() && is_run_folder_name(it->path().filename().string()))
      folders.push_back(it->path());
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) { return a.filename() > b.filename(); });
  if (folders.size() > kLastRuns) folders.resize(kLastRuns);
  std::vector<PanelRun> v;
  for (const auto& f : folders) v.push_back(read_run(f));
  return v;
}

// A file of a run folder, for GET /runs/<folder>/<file> or /runs/<folder>/duts/<file>: every part a
// plain name, no symlink on the way, a regular file. Anything else is "not found".
std::optional<fs::path> run_file(const std::string& rel) {
  std::vector<std::string> parts;
  std::size_t pos = 0;
  while (pos <= rel.size()) {
    const std::size_t end = std::min(rel.find('/', pos), rel.size());
    parts.push_back(rel.substr(pos, end - pos));
    pos = end + 1;
  }
  if (parts.size() < 2 || parts.size() > 3 || (parts.size() == 3 && parts[1] != "duts")) return std::nullopt;
  fs::path p = kRunsDir;
  std::error_code ec;
  for (const auto& part : parts) {
    if (!is_run_folder_name(part) || part.find("..") != std::string::npos) return std::nullopt;
    p /= part;
    if (fs::is_symlink(fs::symlink_status(p, ec))) return std::nullopt;
  }
  if (!fs::is_regular_file(fs::symlink_status(p, ec))) return std::nullopt;
  return p;
}

std::string content_type(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".csv") return "text/csv; charset=utf-8";
  if (e == ".xml") return "application/xml";
  if (e == ".svg") return "image/svg+xml";
  return "text/plain; charset=utf-8";
}

// Constant time in the token's length: a wrong guess says nothing about how much of it was right.
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string cookie_value(const std::string& cookies, const std::string& name) {
  std::size_t pos = 0;
  while (pos < cookies.size()) {
    const std::size_t end = std::min(cookies.find(';', pos), cookies.size());
    std::string kv = cookies.substr(pos, end - pos);
    kv.erase(0, kv.find_first_not_of(' '));
    if (kv.rfind(name + "=", 0) == 0) return kv.substr(name.size() + 1);
    pos = end + 1;
  }
  return "";
}

// The token from the request: ?token= (the first page load; a cookie is then set so the page's
// own requests and its event stream carry it), a cookie, or "Authorization: Bearer".
std::string request_token(const httplib::Request& req) {
  if (req.has_param("token")) return req.get_param_value("token");
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
  return cookie_value(req.get_header_value("Cookie"), "tumblerig_token");
}

void reply_json(httplib::Response& res, int status, const json& j) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

bool split_listen(const std::string& listen, std::string& host, int& port) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  host = listen.substr(0, colon);
  try {
    std::size_t used = 0;
    port = std::stoi(listen.substr(colon + 1), &used);
    return used == listen.size() - colon - 1 && port > 0 && port < 65536;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int cmd_serve(const Options& o) {
  // The fixture map comes from the inputs as they are now; every Start loads and checks them again,
  // as `tumblerig run` would.
  PanelInfo info;
  std::string token, locator;
  if (o.recipe.empty()) {
    std::cerr << "serve: --recipe RECIPE is needed (the fixture map is its devices, Start runs it)\n";
    return sequencer::kExitInvalidInput;
  }
  try {
    const auto recipe = config::load_recipe(o.recipe);
    const auto rig = o.rig.empty() ? config::default_sim_rig() : config::load_rig_config(o.rig);
    config::check_rig_against_recipe(rig, recipe);
    info = {rig.station, recipe.name, o.recipe, rig.source, recipe.dut.part_number.value_or(""),
            recipe.dut.serial_pattern.value_or(""), {}};
    for (std::size_t i = 0; i < recipe.devices.size(); ++i) {
      const auto s = config::dut_socket(rig, recipe, i);
      info.sockets.push_back({s.label, recipe.devices[i].id, config::to_string(recipe.devices[i].model), s.number});
    }
    std::sort(info.sockets.begin(), info.sockets.end(),
              [](const PanelSocket& a, const PanelSocket& b) { return a.number < b.number; });
    token = rig.panel_token;
    locator = store_locator(o, rig);
    if (const char* env = std::getenv("TUMBLERIG_PANEL_TOKEN"); env && *env) token = env;
  } catch (const config::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return sequencer::kExitInvalidInput;
  }
  std::string host;
  int port = 0;
  if (!split_listen(o.listen, host, port)) {
    std::cerr << "--listen " << o.listen << ": expected ADDR:PORT, e.g. 127.0.0.1:8080\n";
    return sequencer::kExitInvalidInput;
  }
  if (host != "127.0.0.1" && token.empty()) {
    std::cerr << "--listen " << o.listen << ": any address but 127.0.0.1 needs a token (the rig config's panel_token "
                 "or the environment's TUMBLERIG_PANEL_TOKEN); refusing to serve without one\n";
    return sequencer::kExitInvalidInput;
  }
  // A browser that closes its event stream makes a write fail; that is no reason to abort a run
  // (SIGPIPE is an abort signal for `tumblerig run`). Blocked before any thread starts, so every
  // server thread has it blocked and such a write just fails with EPIPE. SIGINT/SIGTERM stay the abort.
  sigset_t pipe;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe, nullptr);
  const auto& abort_flag = sequencer::install_abort_signals();

  Live live;
  httplib::Server svr;
  svr.set_payload_max_length(64 * 1024);
  svr.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
    res.set_header("Content-Security-Policy", kPolicy);
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Cache-Control", "no-store");
    if (token.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (!same_token(request_token(req), token)) {
      res.status = 401;
      res.set_content("401: this panel needs its token (?token=...)\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_param("token"))
      res.set_header("Set-Cookie", "tumblerig_token=" + token + "; HttpOnly; SameSite=Strict; Path=/");
    return httplib::Server::HandlerResponse::Unhandled;
  });

  svr.Get("/", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(panel_page(info, last_runs(), shift_yield_fragment(locator, info.station)), "text/html; charset=utf-8");
  });
  svr.Get("/fragment/verdicts", [&](const httplib::Request&, httplib::Response& res) {
    const auto runs = last_runs();
    res.set_content(verdicts_fragment(runs.empty() ? nullptr : &runs.front()), "text/html; charset=utf-8");
  });
  svr.Get("/fragment/yield", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(shift_yield_fragment(locator, info.station), "text/html; charset=utf-8");
  });
  svr.Get("/fragment/runs", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(runs_fragment(last_runs()), "text/html; charset=utf-8");
  });
  svr.Get("/api/state", [&](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(live.m);
    reply_json(res, 200, live.to_json());
  });
  // The serial rule of `tumblerig run` (app/serials.cpp), for the page's hint after each scan.
  svr.Post("/api/serial", [&](const httplib::Request& req, httplib::Response& res) {
    const json body = json::parse(req.body, nullptr, false);
    if (!body.is_object() || !body.value("socket", json()).is_string() || !body.value("serial", json()).is_string())
      return reply_json(res, 400, {{"error", "expected {\"socket\": ..., \"serial\": ...}"}});
    try {
      const auto recipe = config::load_recipe(o.recipe);
      reply_json(res, 200, {{"problem", serial_problem(recipe, body["socket"], body["serial"])}});
    } catch (const config::ConfigError& e) {
      reply_json(res, 500, {{"error", e.what()}});
    }
  });
  svr.Post("/api/start", [&](const httplib::Request& req, httplib::Response& res) {
    const json body = json::parse(req.body, nullptr, false);
    if (!body.is_object() || !body.value("serials", json::object()).is_object())
      return reply_json(res, 400, {{"error", "expected {\"serials\": {\"SOCKET\": \"SN\", ...}}"}});
    Options run = o;
    run.out.clear();  // a new folder under ./runs/, as `tumblerig run` without --out
    run.serials.clear();
    const json serials = body.value("serials", json::object());
    for (const auto& [label, serial] : serials.items()) {
      if (!serial.is_string()) return reply_json(res, 400, {{"error", "socket " + label + ": the serial is not text"}});
      if (!serial.get<std::string>().empty()) run.serials.push_back(label + "=" + serial.get<std::string>());
    }
    for (auto [key, field] : {std::pair{"operator", &run.operator_name}, std::pair{"lot", &run.lot}})
      if (body.contains(key) && body[key].is_string()) *field = body[key].get<std::string>();
    std::unique_lock lock(live.m);
    if (live.running) return reply_json(res, 409, {{"error", "a run is in progress (" + live.run + ")"}});
    if (live.worker.joinable()) live.worker.join();
    live.running = true;
    // The reply waits until the run has its folder (202) or was refused before anything moved (400).
    auto began = std::make_shared<std::promise<std::pair<std::string, std::string>>>();
    auto reply = began->get_future();
    live.worker = std::thread([&live, run, began] {
      bool told = false;
      ScreeningHooks hooks;
      hooks.folder_ready = [&](const std::string& dir) {
        {
          std::lock_guard l(live.m);
          live.phase = "running";
          live.run = fs::path(dir).filename().string();
          live.stop.reset();
          ++live.seq;
        }
        live.changed.notify_all();
        began->set_value({dir, ""});
        told = true;
      };
      hooks.progress = [&](const sequencer::StopProgress& p) {
        {
          std::lock_guard l(live.m);
          live.stop = p;
          ++live.seq;
        }
        live.changed.notify_all();
      };
      ScreeningResult result;
      try {
        result = screen_fixture(run, Prompt{}, hooks);
      } catch (const std::exception& e) {  // not expected (the run reports its faults), but never a dead panel
        spdlog::error("panel run: {}", e.what());
        if (result.refused.empty()) result.refused = e.what();
      }
      if (!told) began->set_value({"", result.refused.empty() ? "the run did not start" : result.refused});
      {
        std::lock_guard l(live.m);
        if (told) live.phase = "finished";
        live.running = false;
        sequencer::clear_abort_flag();  // a Stop ends this run only
        ++live.seq;
      }
      live.changed.notify_all();
      spdlog::info("panel run {}: exit {}", result.dir.empty() ? "refused" : result.dir, result.exit_code);
    });
    lock.unlock();
    const auto [dir, refused] = reply.get();
    if (!refused.empty()) return reply_json(res, 400, {{"error", refused}});
    reply_json(res, 202, {{"run", fs::path(dir).filename().string()}});
  });
  // Stop: the abort flag SIGINT sets, so the run ends as an interrupted `tumblerig run` does.
  svr.Post("/api/stop", [&](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(live.m);
    if (!live.running) return reply_json(res, 409, {{"error", "no run in progress"}});
    sequencer::request_abort();
    reply_json(res, 202, {{"run", live.run}});
  });
  svr.Get("/events", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("X-Accel-Buffering", "no");
    auto sent = std::make_shared<uint64_t>(~uint64_t{0});
    res.set_chunked_content_provider("text/event-stream", [&live, sent](size_t, httplib::DataSink& sink) {
      std::unique_lock lock(live.m);
      // A comment every 10 s keeps idle proxies and the browser's connection open.
      if (!live.changed.wait_for(lock, std::chrono::seconds(10), [&] { return live.seq != *sent || live.closing; }))
        return sink.write(": idle\n\n", 9);
      if (live.closing) return false;
      *sent = live.seq;
      const std::string msg = "data: " + live.to_json().dump() + "\n\n";
      lock.unlock();
      return sink.write(msg.data(), msg.size());
    });
  });
  svr.Get(R"(/runs/(.+))", [&](const httplib::Request& req, httplib::Response& res) {
    const auto p = run_file(req.matches[1]);
    if (!p) {
      res.status = 404;
      return res.set_content("not found\n", "text/plain");
    }
    try {
      res.set_content(config::read_input_file(p->string(), 512u << 20), content_type(*p));
    } catch (const std::exception&) {
      res.status = 404;
      res.set_content("not found\n", "text/plain");
    }
  });

  if (!svr.bind_to_port(host.c_str(), port)) {
    std::cerr << "--listen " << o.listen << ": cannot listen there (address in use or not this machine's)\n";
    return sequencer::kExitInvalidInput;
  }
  // SIGINT or SIGTERM while no run is in progress ends the panel; during a run it aborts the run.
  std::atomic<bool> served{false};
  std::thread watcher([&] {
    while (!served.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::lock_guard lock(live.m);
      if (abort_flag.load() && !live.running) {
        live.closing = true;
        live.changed.notify_all();
        svr.stop();
        break;
      }
    }
  });
  std::cout << "tumblerig panel on http://" << o.listen << "/" << (token.empty() ? "" : " (token required)") << '\n'
            << std::flush;
  svr.listen_after_bind();
  served = true;
  {
    std::lock_guard lock(live.m);
    if (live.running) sequencer::request_abort();
  }
  if (live.worker.joinable()) live.worker.join();
  watcher.join();
  return sequencer::kExitPass;
}

}  // namespace tr::app
