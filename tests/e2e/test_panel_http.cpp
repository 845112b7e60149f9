// The operator panel (`tumblerig serve`) over HTTP, without a browser: who may talk to it (401
// without the token, refusal to serve elsewhere than 127.0.0.1 without one), one run at a time
// (409), Stop as SIGINT's path, text from input escaped, run folders served read-only. The page in
// a real browser: tests/browser/test_panel.py.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

#include "e2e_support.hpp"

// Last: <httplib.h> brings <resolv.h>, whose `_res` macro would rename Eigen's parameters.
#include <httplib.h>

namespace fs = std::filesystem;

namespace {

// A port of this test process's own, so parallel ctest runs do not meet.
int free_port(int k) { return 20000 + (::getpid() * 7 + k * 101) % 20000; }

struct Panel {
  pid_t pid = -1;
  std::string host;
  int port = 0;
  fs::path dir;
  ~Panel() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      e2e::wait_status(pid);
    }
  }
  httplib::Client client() const {
    httplib::Client c(host, port);
    c.set_connection_timeout(2);
    c.set_read_timeout(20);
    return c;
  }
};

// `tumblerig serve` in `dir` (its runs/ go there), answering once GET /api/state does (any status).
void start_panel(Panel& p, const fs::path& dir, const std::vector<std::string>& args, const std::string& host,
                 int k, const std::vector<std::string>& env = {}) {
  p.dir = dir;
  p.host = host;
  p.port = free_port(k);
  e2e::Spawn s;
  s.args = {"serve", "--listen", host + ":" + std::to_string(p.port), "-q"};
  s.args.insert(s.args.end(), args.begin(), args.end());
  s.cwd = dir.string();
  s.env = env;
  s.out_file = (dir / "serve.log").string();
  p.pid = e2e::spawn(s);
  for (int i = 0; i < 300; ++i) {
    if (auto r = p.client().Get("/api/state")) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  FAIL() << "the panel did not answer; its log: " << e2e::slurp(dir / "serve.log");
}

std::string recipe_with_samples(const fs::path& dir, int samples, const std::string& serial_pattern = "") {
  auto j = e2e::read_json(e2e::fixture("recipes/paper_procedure.json"));
  j["capture"]["samples"] = samples;
  if (!serial_pattern.empty()) j["dut"] = {{"serial_pattern", serial_pattern}};
  const auto p = dir / ("samples" + std::to_string(samples) + ".json");
  std::ofstream(p) << j.dump(2);
  return p.string();
}

const char* kToken = "panel-test-token-0123456789";

nlohmann::json state(const Panel& p) {
  auto r = p.client().Get("/api/state", {{"Authorization", std::string("Bearer ") + kToken}});
  return r && r->status == 200 ? nlohmann::json::parse(r->body) : nlohmann::json();
}

nlohmann::json wait_finished(const Panel& p) {
  for (int i = 0; i < 1200; ++i) {
    const auto s = state(p);
    if (s.is_object() && s["phase"] == "finished") return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return {};
}

const std::string kStart = R"({"serials": {"mpu": "SN-0001", "lsm": "SN-0002"}, "operator": "op1"})";

}  // namespace

TEST(Panel, LoopbackServesThePageWithoutAToken) {
  const auto dir = e2e::fresh_dir("panel-loopback");
  Panel p;
  start_panel(p, dir, {"--recipe", recipe_with_samples(dir, 20)}, "127.0.0.1", 1);
  auto r = p.client().Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("data-socket=\"mpu\""), std::string::npos);
  EXPECT_NE(r->body.find("data-socket=\"lsm\""), std::string::npos);
  EXPECT_EQ(r->get_header_value("Content-Security-Policy").find("default-src 'none'"), 0u);
}

TEST(Panel, AnotherAddressWithoutATokenIsRefused) {
  const auto dir = e2e::fresh_dir("panel-notoken");
  const auto recipe = recipe_with_samples(dir, 20);
  const auto r = e2e::run_cli("serve --recipe " + e2e::q(recipe) + " --listen 127.0.0.2:" +
                              std::to_string(free_port(2)));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("needs a token"), std::string::npos) << r.out;
}

// On 127.0.0.2 (loopback, but not 127.0.0.1) with the environment's token: every route is 401
// without it or with a wrong one; ?token= (setting a cookie), the cookie and Bearer are let in.
TEST(Panel, EveryRequestWithoutTheTokenGets401) {
  const auto dir = e2e::fresh_dir("panel-token");
  Panel p;
  start_panel(p, dir, {"--recipe", recipe_with_samples(dir, 20)}, "127.0.0.2", 3,
              {std::string("TUMBLERIG_PANEL_TOKEN=") + kToken});
  auto c = p.client();
  for (const char* path : {"/", "/api/state", "/events", "/fragment/runs", "/fragment/verdicts", "/fragment/yield",
                           "/runs/x/report.json", "/nothing"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    auto wrong = c.Get(std::string(path) + "?token=panel-test-token-0123456788");
    ASSERT_TRUE(wrong) << path;
    EXPECT_EQ(wrong->status, 401) << path;
  }
  for (const char* path : {"/api/start", "/api/stop", "/api/serial"}) {
    auto r = c.Post(path, kStart, "application/json");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  EXPECT_FALSE(fs::exists(dir / "runs")) << "a refused Start made a run folder";

  auto in = c.Get(std::string("/?token=") + kToken);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->status, 200);
  const std::string cookie = in->get_header_value("Set-Cookie");
  EXPECT_EQ(cookie.find(std::string("tumblerig_token=") + kToken), 0u) << cookie;
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  auto by_cookie = c.Get("/api/state", {{"Cookie", std::string("tumblerig_token=") + kToken}});
  ASSERT_TRUE(by_cookie);
  EXPECT_EQ(by_cookie->status, 200);
  EXPECT_EQ(nlohmann::json::parse(by_cookie->body)["phase"], "idle");
  auto by_bearer = c.Get("/fragment/runs", {{"Authorization", std::string("Bearer ") + kToken}});
  ASSERT_TRUE(by_bearer);
  EXPECT_EQ(by_bearer->status, 200);
}

// The token from the rig config's panel_token (no environment): the same 401 without it, 200 with it.
TEST(Panel, TheRigConfigsTokenGuardsEveryRequest) {
  const auto dir = e2e::fresh_dir("panel-rigtoken");
  const auto rig = dir / "rig.json";
  std::ofstream(rig) << nlohmann::json{{"kind", "sim"}, {"station", "st-token"}, {"panel_token", kToken}}.dump();
  Panel p;
  start_panel(p, dir, {"--recipe", recipe_with_samples(dir, 20), "--rig", rig.string()}, "127.0.0.2", 7);
  auto c = p.client();
  for (const char* path : {"/", "/api/state", "/fragment/yield"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    auto ok = c.Get(path, {{"Authorization", std::string("Bearer ") + kToken}});
    ASSERT_TRUE(ok) << path;
    EXPECT_EQ(ok->status, 200) << path;
  }
  auto page = c.Get("/", {{"Authorization", std::string("Bearer ") + kToken}});
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find("station st-token"), std::string::npos);
  EXPECT_NE(page->body.find("No results stored yet"), std::string::npos);  // the shift's yield, before any run
}

// A long run (20000 samples per stop): a second Start is 409 and makes no folder; Stop ends the run
// ABORTED with the motor disabled, as SIGINT does; then Start works again.
TEST(Panel, OneRunAtATimeAndStopIsSigintsPath) {
  const auto dir = e2e::fresh_dir("panel-409");
  Panel p;
  start_panel(p, dir, {"--recipe", recipe_with_samples(dir, 20000)}, "127.0.0.1", 4);
  auto c = p.client();
  auto stop_idle = c.Post("/api/stop", "", "application/json");
  ASSERT_TRUE(stop_idle);
  EXPECT_EQ(stop_idle->status, 409);
  auto first = c.Post("/api/start", kStart, "application/json");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 202) << first->body;
  const std::string run = nlohmann::json::parse(first->body)["run"];
  auto second = c.Post("/api/start", R"({"serials": {"mpu": "SN-0003", "lsm": "SN-0004"}})", "application/json");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 409);
  EXPECT_NE(second->body.find("a run is in progress"), std::string::npos) << second->body;
  size_t folders = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "runs")) ++folders;
  EXPECT_EQ(folders, 1u);
  // Stop once the first stop is captured: mid-run.
  for (int i = 0; i < 600 && !state(p).contains("stop"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(state(p).contains("stop")) << "no progress event";
  auto stop = c.Post("/api/stop", "", "application/json");
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, 202);
  const auto done = wait_finished(p);
  ASSERT_TRUE(done.is_object()) << "the run did not end after Stop";
  const auto rep = e2e::read_json(dir / "runs" / run / "report.json");
  EXPECT_EQ(rep["outcome"], "ABORTED");
  EXPECT_EQ(rep["motion"]["table"]["enabled_at_end"], false);
  EXPECT_EQ(rep["devices"][0]["serial"], "SN-0001");
  EXPECT_LT(done["stop"]["done"].get<int>(), done["stop"]["total"].get<int>());
  // The flag is cleared with the run: the next Start runs (and is stopped again).
  auto again = c.Post("/api/start", R"({"serials": {"mpu": "SN-0005", "lsm": "SN-0006"}})", "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 202) << again->body;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(state(p)["phase"], "running");
  c.Post("/api/stop", "", "application/json");
  EXPECT_TRUE(wait_finished(p).is_object());
}

// The serial rule is run's (app/serials.cpp): a bad serial is refused before anything moves, with
// its message; and everything from input in the page is escaped: a serial_pattern and a planted
// report.json holding <script> and an <img onerror>.
TEST(Panel, SerialsAreCheckedByRunsRuleAndInputIsEscaped) {
  const auto dir = e2e::fresh_dir("panel-escape");
  const std::string pattern = "^(SN-[0-9]{4}|<script>alert\\(1\\)</script>)$";
  Panel p;
  start_panel(p, dir, {"--recipe", recipe_with_samples(dir, 20, pattern)}, "127.0.0.1", 5);
  auto c = p.client();
  auto bad = c.Post("/api/serial", R"({"socket": "mpu", "serial": "<script>alert(1)</script>"})", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 200);
  EXPECT_NE(nlohmann::json::parse(bad->body)["problem"].get<std::string>().find("is not a serial"), std::string::npos);
  auto off = c.Post("/api/serial", R"({"socket": "mpu", "serial": "XX-0001"})", "application/json");
  EXPECT_NE(nlohmann::json::parse(off->body)["problem"].get<std::string>().find("does not match the recipe's "
                                                                                "dut.serial_pattern"),
            std::string::npos);
  auto good = c.Post("/api/serial", R"({"socket": "mpu", "serial": "SN-0001"})", "application/json");
  EXPECT_EQ(nlohmann::json::parse(good->body)["problem"], "");
  auto refused = c.Post("/api/start", R"({"serials": {"mpu": "<script>alert(1)</script>", "lsm": "SN-0002"}})",
                        "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 400);
  EXPECT_NE(refused->body.find("is not a serial"), std::string::npos) << refused->body;
  EXPECT_FALSE(fs::exists(dir / "runs") && !fs::is_empty(dir / "runs")) << "a refused Start made a run folder";

  fs::create_directories(dir / "runs" / "20260101-000000-planted");
  std::ofstream(dir / "runs" / "20260101-000000-planted" / "report.json") << R"({"outcome": "FAIL<b>",
    "error": "<img src=x onerror=alert(2)>",
    "devices": [{"id": "<script>alert(3)</script>", "model": "mpu9250", "serial": "<script>alert(4)</script>",
                 "socket": {"label": "A\"1", "number": 1}, "outcome": "FAIL",
                 "checks": [{"name": "bias_x", "passed": false, "message": "<script>alert(5)</script>"}]}]})";
  for (const char* path : {"/", "/fragment/runs", "/fragment/verdicts"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    const std::string& b = r->body;
    for (const char* raw : {"<script>alert", "<img", "FAIL<b>", "A\"1"}) EXPECT_EQ(b.find(raw), std::string::npos) << path << ": " << raw;
    if (std::string(path) != "/fragment/runs") {
      EXPECT_NE(b.find("&lt;script&gt;alert(5)&lt;/script&gt;"), std::string::npos) << path;
      EXPECT_NE(b.find("&lt;img src=x onerror=alert(2)&gt;"), std::string::npos) << path;
    }
    EXPECT_NE(b.find("&lt;script&gt;alert(4)&lt;/script&gt;"), std::string::npos) << path;
  }
  // The page's one script is its own; the pattern is in it only escaped.
  auto page = c.Get("/");
  EXPECT_NE(page->body.find("&lt;script&gt;alert\\(1\\)&lt;/script&gt;"), std::string::npos);
}

// GET /runs/<folder>/<file>: a run folder's files read-only; no way out of runs/, no symlink
// followed, nothing but GET.
TEST(Panel, RunFoldersAreServedReadOnlyWithoutTraversal) {
  const auto dir = e2e::fresh_dir("panel-files");
  fs::create_directories(dir / "runs" / "r1" / "duts");
  std::ofstream(dir / "runs" / "r1" / "report.json") << R"({"outcome": "PASS", "devices": []})";
  std::ofstream(dir / "runs" / "r1" / "report.html") << "<p>report</p>";
  std::ofstream(dir / "runs" / "r1" / "duts" / "SN1.x.json") << "{}";
  std::ofstream(dir / "secret.txt") << "secret";
  fs::create_symlink(dir / "secret.txt", dir / "runs" / "r1" / "link.txt");
  fs::create_directory_symlink(dir, dir / "runs" / "up");
  Panel p;
  start_panel(p, dir, {"--recipe", recipe_with_samples(dir, 20)}, "127.0.0.1", 6);
  auto c = p.client();
  auto html = c.Get("/runs/r1/report.html");
  ASSERT_TRUE(html);
  EXPECT_EQ(html->status, 200);
  EXPECT_EQ(html->body, "<p>report</p>");
  EXPECT_EQ(html->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(c.Get("/runs/r1/duts/SN1.x.json")->status, 200);
  for (const char* path : {"/runs/../secret.txt", "/runs/r1/../../secret.txt", "/runs/%2e%2e/secret.txt",
                           "/runs/r1/%2e%2e/%2e%2e/secret.txt", "/runs/r1/link.txt", "/runs/up/secret.txt",
                           "/runs/up/runs/r1/report.json", "/runs/r1", "/runs/r1/", "/runs//etc/passwd",
                           "/runs/r1/duts/../report.json", "/runs/.hidden/x"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(r->body.find("secret"), std::string::npos) << path;
  }
  auto put = c.Put("/runs/r1/report.json", "{}", "application/json");
  ASSERT_TRUE(put);
  EXPECT_NE(put->status, 200);
  EXPECT_EQ(e2e::slurp(dir / "runs" / "r1" / "report.json"), R"({"outcome": "PASS", "devices": []})");
  // The panel lists the run with its report.html link.
  auto runs = c.Get("/fragment/runs");
  EXPECT_NE(runs->body.find("href=\"/runs/r1/report.html\""), std::string::npos) << runs->body;
}
