#include "app/panel_page.hpp"

#include <algorithm>

#include "html/escape.hpp"

namespace tr::app {

using nlohmann::json;

namespace {

std::string str(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// A report's outcome word as a CSS class: only the four outcomes the record has, never free text.
std::string outcome_class(const std::string& outcome) {
  for (const char* o : {"PASS", "FAIL", "ERROR", "ABORTED"})
    if (outcome == o) return o;
  return "UNKNOWN";
}

// The sockets of a report's devices in socket-number order (devices without a socket: recipe order).
std::vector<const json*> devices_by_socket(const json& report) {
  std::vector<const json*> v;
  if (report.is_object() && report.contains("devices") && report["devices"].is_array())
    for (const auto& d : report["devices"]) v.push_back(&d);
  auto number = [](const json* d) {
    return d->contains("socket") && (*d)["socket"].contains("number") && (*d)["socket"]["number"].is_number_integer()
               ? (*d)["socket"]["number"].get<int>()
               : 1 << 20;
  };
  std::stable_sort(v.begin(), v.end(), [&](const json* a, const json* b) { return number(a) < number(b); });
  return v;
}

std::string socket_label(const json& d) {
  if (d.contains("socket") && d["socket"].is_object()) return str(d["socket"], "label");
  return str(d, "id");
}

constexpr const char* kStyle = R"CSS(
*{box-sizing:border-box}
body{margin:0;font:16px/1.35 system-ui,sans-serif;background:#f3f4f6;color:#111}
header{display:flex;align-items:center;gap:1em;padding:.6em 1em;background:#1f2937;color:#fff}
header h1{font-size:1.25em;margin:0}
header .meta{opacity:.85;font-size:.9em;flex:1}
button{font:inherit;border:0;border-radius:.4em;padding:.6em 1.2em;cursor:pointer}
button:disabled{opacity:.4;cursor:default}
#start{background:#15803d;color:#fff;font-size:1.4em;padding:.7em 2em}
#stop{background:#b91c1c;color:#fff;font-size:1.4em;padding:.7em 2em}
#fullscreen{background:#374151;color:#fff}
main{display:grid;grid-template-columns:minmax(0,3fr) minmax(260px,2fr);gap:1em;padding:1em}
section{background:#fff;border-radius:.5em;padding:1em;box-shadow:0 1px 3px #0002}
h2{font-size:1.05em;margin:0 0 .6em}
.sockets{display:grid;grid-template-columns:repeat(auto-fill,minmax(170px,1fr));gap:.6em}
.socket{border:2px solid #d1d5db;border-radius:.4em;padding:.5em}
.socket .label{font-weight:700;font-size:1.1em}
.socket .device{color:#555;font-size:.85em}
.socket input{width:100%;font:inherit;font-family:ui-monospace,monospace;padding:.35em;margin-top:.3em;border:2px solid #9ca3af;border-radius:.3em}
.socket input.ok{border-color:#15803d}
.socket input.bad{border-color:#b91c1c;background:#fef2f2}
.hint{min-height:1.2em;font-size:.8em;color:#b91c1c;overflow-wrap:anywhere}
.who{display:flex;gap:.6em;margin:.8em 0}
.who input{font:inherit;padding:.3em;width:100%}
.controls{display:flex;gap:1em;align-items:center;margin-top:.8em}
#message{color:#b91c1c;font-weight:600;overflow-wrap:anywhere}
.progress{display:flex;gap:1em;align-items:center}
#dial{width:200px;height:200px;flex:none}
.numbers div{margin:.2em 0}
.numbers b{display:inline-block;min-width:5.5em;color:#555;font-weight:400}
#phase{font-weight:700;font-size:1.2em}
.bar{height:.7em;background:#e5e7eb;border-radius:.35em;overflow:hidden;margin-top:.6em}
.bar div{height:100%;width:0;background:#2563eb;transition:width .2s}
.results{grid-column:1/-1}
.run-banner{font-size:1.2em;font-weight:700;margin-bottom:.6em;overflow-wrap:anywhere}
.verdicts{display:grid;grid-template-columns:repeat(auto-fill,minmax(220px,1fr));gap:.8em;align-items:start}
.verdict{border-radius:.5em;padding:.7em;color:#fff;background:#6b7280}
.verdict .big{font-size:3.2em;font-weight:800;letter-spacing:.04em;line-height:1.1}
.verdict .serial{font-family:ui-monospace,monospace;overflow-wrap:anywhere}
.verdict ul{margin:.4em 0 0;padding-left:1.1em;font-size:.85em;overflow-wrap:anywhere;max-height:14em;overflow-y:auto}
.PASS{background:#15803d}.FAIL{background:#b91c1c}.ERROR{background:#b45309}.ABORTED{background:#6b21a8}
.run-banner.PASS,.run-banner.FAIL,.run-banner.ERROR,.run-banner.ABORTED{color:#fff;padding:.3em .6em;border-radius:.3em}
table{border-collapse:collapse;width:100%;font-size:.9em}
td,th{border-bottom:1px solid #e5e7eb;padding:.3em .4em;text-align:left;vertical-align:top;overflow-wrap:anywhere}
td.outcome span{color:#fff;padding:0 .4em;border-radius:.2em}
th,td.outcome,td.files{white-space:nowrap;overflow-wrap:normal}
.muted{color:#666}
:fullscreen body{font-size:20px}
)CSS";

constexpr const char* kScript = R"JS(
'use strict';
const $ = (id) => document.getElementById(id);
const inputs = Array.from(document.querySelectorAll('input.serial'));
const pattern = document.body.dataset.pattern;
const fileSafe = /^[A-Za-z0-9_-][A-Za-z0-9._-]{0,63}$/;
// A hint while typing; the server's answer (the same rule code as `tumblerig run`) decides.
function localHint(el) {
  const v = el.value.trim();
  let ok = v === '' || fileSafe.test(v);
  if (ok && v !== '' && pattern) { try { ok = new RegExp('^(?:' + pattern + ')$').test(v); } catch (e) {} }
  el.classList.toggle('bad', !ok);
  el.classList.remove('ok');
}
async function serverCheck(el) {
  const hint = el.parentElement.querySelector('.hint');
  const r = await fetch('/api/serial', {method: 'POST', headers: {'Content-Type': 'application/json'},
                                       body: JSON.stringify({socket: el.dataset.socket, serial: el.value.trim()})});
  const j = await r.json();
  hint.textContent = j.problem || '';
  el.classList.toggle('bad', !!j.problem);
  el.classList.toggle('ok', !j.problem);
}
inputs.forEach((el, i) => {
  el.addEventListener('input', () => localHint(el));
  el.addEventListener('keydown', (e) => {
    if (e.key !== 'Enter') return;
    e.preventDefault();
    serverCheck(el);
    if (i + 1 < inputs.length) inputs[i + 1].focus(); else $('start').focus();
  });
});
let running = false;
async function start() {
  if (running) return;
  $('message').textContent = '';
  const serials = {};
  inputs.forEach((el) => { serials[el.dataset.socket] = el.value.trim(); });
  const r = await fetch('/api/start', {method: 'POST', headers: {'Content-Type': 'application/json'},
      body: JSON.stringify({serials: serials, operator: $('operator').value, lot: $('lot').value})});
  const j = await r.json().catch(() => ({}));
  if (r.status !== 202) $('message').textContent = (r.status === 409 ? 'refused: ' : '') + (j.error || r.statusText);
}
async function stop() { await fetch('/api/stop', {method: 'POST'}); }
$('start').addEventListener('click', start);
$('stop').addEventListener('click', stop);
document.addEventListener('keydown', (e) => {
  const t = e.target.tagName;
  if (e.key === ' ' && t !== 'INPUT' && t !== 'TEXTAREA' && t !== 'BUTTON') { e.preventDefault(); start(); }
});
$('fullscreen').addEventListener('click', () => {
  if (document.fullscreenElement) document.exitFullscreen(); else document.documentElement.requestFullscreen();
});
let shownRun = null;
async function refreshRuns() {
  $('results').innerHTML = await (await fetch('/fragment/verdicts')).text();
  $('runs').innerHTML = await (await fetch('/fragment/runs')).text();
  $('yield').innerHTML = await (await fetch('/fragment/yield')).text();
}
function show(s) {
  running = s.phase === 'running';
  document.body.dataset.phase = s.phase;
  $('phase').textContent = {idle: 'ready', running: 'running', finished: 'finished'}[s.phase] || s.phase;
  $('start').disabled = running;
  $('stop').disabled = !running;
  inputs.forEach((el) => { el.disabled = running; });
  if (s.stop) {
    $('segment').textContent = s.stop.segment;
    $('stopno').textContent = s.stop.index + '/' + s.stop.count;
    $('angle').textContent = s.stop.angle_deg.toFixed(1) + '°';
    $('eta').textContent = Math.round(s.stop.eta_s) + ' s rig time';
    $('done').textContent = s.stop.done + '/' + s.stop.total;
    $('needle').setAttribute('transform', 'rotate(' + s.stop.angle_deg + ' 100 100)');
    $('dialtext').textContent = s.stop.angle_deg.toFixed(0) + '°';
    $('bar').style.width = (100 * s.stop.done / Math.max(1, s.stop.total)) + '%';
  }
  if (running && s.run !== shownRun) { $('results').innerHTML = ''; }
  if (s.phase === 'finished' && s.run !== shownRun) {
    shownRun = s.run;
    refreshRuns().then(() => $('results').scrollIntoView({block: 'start'}));
  }
  if (s.phase === 'running') shownRun = null;
}
const events = new EventSource('/events');
events.onmessage = (e) => show(JSON.parse(e.data));
events.onerror = () => { $('phase').textContent = 'reconnecting…'; };
)JS";

std::string dial_svg() {
  std::string ticks;
  for (int a = 0; a < 360; a += 15) {
    const bool major = a % 90 == 0;
    ticks += "<line x1=\"100\" y1=\"" + std::string(major ? "10" : "16") + "\" x2=\"100\" y2=\"24\" transform=\"rotate(" +
             std::to_string(a) + " 100 100)\" stroke=\"#374151\" stroke-width=\"" + (major ? "3" : "1.5") + "\"/>";
  }
  return "<svg id=\"dial\" viewBox=\"0 0 200 200\" role=\"img\" aria-label=\"turntable angle\">"
         "<circle cx=\"100\" cy=\"100\" r=\"92\" fill=\"#f9fafb\" stroke=\"#374151\" stroke-width=\"3\"/>" +
         ticks +
         "<text x=\"100\" y=\"44\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">0°</text>"
         "<text x=\"160\" y=\"104\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">90°</text>"
         "<text x=\"100\" y=\"164\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">180°</text>"
         "<text x=\"40\" y=\"104\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">270°</text>"
         "<g id=\"needle\" transform=\"rotate(0 100 100)\"><line x1=\"100\" y1=\"100\" x2=\"100\" y2=\"22\" "
         "stroke=\"#2563eb\" stroke-width=\"5\" stroke-linecap=\"round\"/><circle cx=\"100\" cy=\"22\" r=\"6\" "
         "fill=\"#2563eb\"/></g><circle cx=\"100\" cy=\"100\" r=\"7\" fill=\"#1f2937\"/>"
         "<text id=\"dialtext\" x=\"100\" y=\"130\" text-anchor=\"middle\" font-size=\"20\" font-weight=\"700\">–</text>"
         "</svg>";
}

}  // namespace

std::string verdicts_fragment(const PanelRun* run) {
  if (!run) return "";
  std::string out;
  const std::string outcome = run->report.is_object() ? str(run->report, "outcome") : "";
  out += "<div class=\"run-banner " + outcome_class(outcome) + "\" id=\"run-outcome\" data-outcome=\"" +
         html::escape(outcome) + "\">" + html::escape(run->folder) + ": " +
         html::escape(outcome.empty() ? "no report.json" : outcome);
  if (const std::string err = run->report.is_object() ? str(run->report, "error") : ""; !err.empty())
    out += " — " + html::escape(err);
  out += "</div><div class=\"verdicts\">";
  for (const json* d : devices_by_socket(run->report)) {
    const std::string o = str(*d, "outcome");
    const std::string label = socket_label(*d);
    out += "<div class=\"verdict " + outcome_class(o) + "\" data-socket=\"" + html::escape(label) + "\" data-outcome=\"" +
           html::escape(o) + "\"><div class=\"sock\">socket " + html::escape(label) + " · " +
           html::escape(str(*d, "id")) + " · " + html::escape(str(*d, "model")) + "</div><div class=\"serial\">" +
           html::escape(str(*d, "serial")) + "</div><div class=\"big\">" + html::escape(o) + "</div>";
    std::string failed;
    if (const std::string err = str(*d, "error"); !err.empty()) failed += "<li>" + html::escape(err) + "</li>";
    if (d->contains("checks") && (*d)["checks"].is_array())
      for (const auto& c : (*d)["checks"])
        if (c.contains("passed") && c["passed"] == false)
          failed += "<li class=\"failed-check\"><b>" + html::escape(str(c, "name")) + "</b> " +
                    html::escape(str(c, "message")) + "</li>";
    if (!failed.empty()) out += "<ul>" + failed + "</ul>";
    out += "</div>";
  }
  return out + "</div>";
}

std::string runs_fragment(const std::vector<PanelRun>& runs) {
  if (runs.empty()) return "<p class=\"muted\">No runs yet in ./runs/.</p>";
  std::string out = "<table><tr><th>run</th><th>outcome</th><th>sockets</th><th>files</th></tr>";
  for (const auto& r : runs) {
    const std::string outcome = r.report.is_object() ? str(r.report, "outcome") : "";
    const std::string base = "/runs/" + html::escape(r.folder) + "/";
    std::string sockets;
    for (const json* d : devices_by_socket(r.report)) {
      const std::string serial = str(*d, "serial");
      sockets += (sockets.empty() ? "" : ", ") + html::escape(socket_label(*d)) +
                 (serial.empty() ? "" : " " + html::escape(serial)) + " " + html::escape(str(*d, "outcome"));
    }
    out += "<tr class=\"run\"><td>" + html::escape(r.folder) + "</td><td class=\"outcome\"><span class=\"" +
           outcome_class(outcome) + "\">" + html::escape(outcome.empty() ? "–" : outcome) + "</span></td><td>" +
           sockets + "</td><td class=\"files\">" +
           (r.has_report_html ? "<a class=\"report-html\" href=\"" + base + "report.html\">report.html</a> " : "") +
           (r.report.is_object() ? "<a href=\"" + base + "report.json\">report.json</a>" : "") + "</td></tr>";
  }
  return out + "</table>";
}

std::string panel_page(const PanelInfo& info, const std::vector<PanelRun>& last_runs, const std::string& yield_html) {
  std::string sockets;
  for (const auto& s : info.sockets)
    sockets += "<div class=\"socket\"><div class=\"label\">" + html::escape(s.label) +
               " <span class=\"muted\">#" + std::to_string(s.number) + "</span></div><div class=\"device\">" +
               html::escape(s.device) + " · " + html::escape(s.model) +
               "</div><input class=\"serial\" autocomplete=\"off\" spellcheck=\"false\" data-socket=\"" +
               html::escape(s.label) + "\" aria-label=\"serial for socket " + html::escape(s.label) +
               "\" placeholder=\"scan serial\"><div class=\"hint\"></div></div>";
  std::string meta = "station " + html::escape(info.station) + " · recipe " + html::escape(info.recipe_name);
  if (!info.part_number.empty()) meta += " · part " + html::escape(info.part_number);
  if (!info.serial_pattern.empty()) meta += " · serial pattern <code>" + html::escape(info.serial_pattern) + "</code>";
  return std::string("<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\">"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                     "<title>tumblerig panel</title><style>") +
         kStyle + "</style></head><body data-phase=\"idle\" data-pattern=\"" + html::escape(info.serial_pattern) +
         "\"><header><h1>tumblerig</h1><div class=\"meta\">" + meta +
         "</div><button id=\"fullscreen\" title=\"full size, for touch screens\"><svg width=\"14\" height=\"14\" "
         "viewBox=\"0 0 14 14\" fill=\"none\" stroke=\"currentColor\" stroke-width=\"2\"><path d=\"M1 5V1h4M9 1h4v4M13 "
         "9v4H9M5 13H1V9\"/></svg> full size</button></header><main>"
         "<section><h2>Fixture</h2><div class=\"sockets\" id=\"sockets\">" +
         sockets +
         "</div><div class=\"who\"><input id=\"operator\" placeholder=\"operator\" maxlength=\"128\">"
         "<input id=\"lot\" placeholder=\"lot\" maxlength=\"128\"></div><div class=\"controls\">"
         "<button id=\"start\">Start</button><button id=\"stop\" disabled>Stop</button>"
         "<span class=\"muted\">space bar: Start</span></div><div id=\"message\" role=\"alert\"></div></section>"
         "<section><h2>Progress</h2><div class=\"progress\">" +
         dial_svg() +
         "<div class=\"numbers\"><div id=\"phase\">connecting…</div><div><b>segment</b><span id=\"segment\">–</span>"
         "</div><div><b>stop</b><span id=\"stopno\">–</span></div><div><b>angle</b><span id=\"angle\">–</span></div>"
         "<div><b>all stops</b><span id=\"done\">–</span></div><div><b>ETA</b><span id=\"eta\">–</span></div></div>"
         "</div><div class=\"bar\"><div id=\"bar\"></div></div></section>"
         "<section class=\"results\"><h2>Verdicts</h2><div id=\"results\">" +
         verdicts_fragment(last_runs.empty() ? nullptr : &last_runs.front()) +
         "</div></section><section class=\"results\"><h2>Last runs</h2><div id=\"runs\">" + runs_fragment(last_runs) +
         "</div><div id=\"yield\">" + yield_html + "</div></section></main><script>" + kScript +
         "</script></body></html>";
}

}  // namespace tr::app
