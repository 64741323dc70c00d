#include "report_html.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "command.hpp"

namespace host {

namespace {

namespace fs = std::filesystem;

std::string file_of(const nlohmann::json& j) { return fs::path(j.get<std::string>()).filename().string(); }

std::string num(const nlohmann::json& j, const char* fmt = "%.3f") {
  if (!j.is_number()) return html_escape(j.dump());
  char b[64];
  std::snprintf(b, sizeof b, fmt, j.get<double>());
  return b;
}

std::string stat(const nlohmann::json& s) {
  if (!s.is_object() || !s.contains("mean")) return "–";
  return num(s["mean"]) + " / " + num(s["max"]);
}

// Once every picture and video has loaded (or failed), the page records how many rendered:
// the headless-Chromium test reads these attributes, and a reader sees a broken picture named.
constexpr const char* kCheckScript = R"(<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  var el = document.getElementById('render-check');
  el.setAttribute('data-images', imgs.length);
  el.setAttribute('data-images-loaded', ok.length);
  el.textContent = ok.length + ' of ' + imgs.length + ' pictures shown' +
    (bad.length ? '; missing: ' + bad.map(function (i) { return i.getAttribute('src'); }).join(', ') : '');
});
</script>)";

constexpr const char* kStyle = R"(<style>
body { font-family: 'DejaVu Sans', sans-serif; margin: 24px; color: #222; max-width: 1400px; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 28px; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 13px; } td, th { border: 1px solid #ccc; padding: 4px 8px; text-align: right; }
th { background: #f0f0f0; } td:first-child, th:first-child { text-align: left; }
img, video { max-width: 100%; border: 1px solid #ddd; margin: 4px 0; }
.shots { display: flex; flex-wrap: wrap; gap: 8px; } .shots figure { margin: 0; max-width: 48%; }
figcaption { font-size: 12px; color: #555; } pre { background: #f6f6f6; padding: 8px; font-size: 12px; overflow: auto; }
#render-check { font-size: 11px; color: #888; margin-top: 32px; }
</style>)";

}  // namespace

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string write_report_html(const nlohmann::json& r, const std::string& out_dir) {
  std::ostringstream h;
  const std::string name = r.value("scenario", std::string("dronecine run"));
  h << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>" << html_escape(name) << "</title>" << kStyle
    << "</head><body>\n<h1>" << html_escape(name) << "</h1>\n";
  static const std::set<std::string> known = {"scenario", "duration_s", "ticks", "roadmap", "simulation_ms", "trajectory_hash",
                                              "coordination", "drones", "shots", "video", "total_ms"};
  h << "<h2>Summary</h2>\n<table>\n";
  h << "<tr><td>simulated</td><td>" << num(r.value("duration_s", nlohmann::json()), "%.1f s") << " in "
    << r.value("ticks", 0) << " ticks (" << num(r.value("simulation_ms", nlohmann::json()), "%.0f ms") << ")</td></tr>\n";
  if (r.contains("roadmap"))
    h << "<tr><td>roadmap</td><td>" << html_escape(r["roadmap"].value("summary", std::string())) << "</td></tr>\n";
  if (r.contains("coordination"))
    h << "<tr><td>coordination</td><td>" << r["coordination"].value("assignments", 0) << " assignments, "
      << r["coordination"].value("repairs", 0) << " repairs</td></tr>\n";
  h << "<tr><td>trajectory hash</td><td>" << html_escape(r.value("trajectory_hash", std::string())) << "</td></tr>\n</table>\n";

  if (r.contains("drones") && r["drones"].is_array()) {
    h << "<h2>Drones</h2>\n<table>\n<tr><th>drone</th><th>plans</th><th>tracking error (m, mean / max)</th>"
         "<th>min clearance (m)</th><th>framing error: position</th><th>size</th><th>view angle</th>"
         "<th>all framed targets visible</th><th>final mode</th></tr>\n";
    for (const auto& d : r["drones"]) {
      const auto fe = d.value("framing_error", nlohmann::json::object());
      h << "<tr><td>" << html_escape(d.value("name", std::string())) << "</td><td>" << d.value("plans", 0) << "</td><td>"
        << stat(d.value("tracking_error_m", nlohmann::json())) << "</td><td>" << num(d.value("min_clearance_m", nlohmann::json()), "%.2f")
        << "</td><td>" << stat(fe.value("position", nlohmann::json())) << "</td><td>" << stat(fe.value("size", nlohmann::json()))
        << "</td><td>" << stat(fe.value("view_angle", nlohmann::json())) << "</td><td>"
        << num(d.value("framed_fraction_all_targets_visible", nlohmann::json()), "%.2f") << "</td><td>"
        << html_escape(d.value("final_mode", std::string())) << "</td></tr>\n";
    }
    h << "</table>\n<p style='font-size:12px'>Framing errors are distances to the request, mean / max over the framed "
         "ticks: 0 is as requested, 2 is opposite.</p>\n";
  }

  h << "<h2>Top view</h2>\n<img src='topview.svg' alt='top view'>\n";
  if (r.contains("drones")) {
    h << "<h2>Framing error</h2>\n";
    for (const auto& d : r["drones"]) {
      const std::string plot = d.value("name", std::string()) + "_framing_error.svg";
      if (fs::exists(fs::path(out_dir) / plot)) h << "<img src='" << html_escape(plot) << "' alt='framing error'>\n";
    }
  }
  if (r.contains("video") && r["video"].contains("files") && !r["video"]["files"].empty()) {
    h << "<h2>Videos</h2>\n";
    for (const auto& f : r["video"]["files"])
      h << "<figure><video controls preload='metadata' src='" << html_escape(file_of(f)) << "'></video><figcaption>"
        << html_escape(file_of(f)) << "</figcaption></figure>\n";
  }
  if (r.contains("shots") && r["shots"].is_array() && !r["shots"].empty()) {
    h << "<h2>Shots</h2>\n";
    for (const auto& s : r["shots"]) {
      h << "<h3>" << html_escape(s.value("name", std::string())) << " at " << num(s.value("t", nlohmann::json()), "%.1f s")
        << "</h3>\n<div class='shots'>\n";
      const auto files = s.value("files", nlohmann::json::array());
      bool sheet = false;
      for (const auto& f : files) sheet = sheet || file_of(f).find("_contact_sheet") != std::string::npos;
      for (const auto& f : files) {
        const std::string fn = file_of(f);
        // With a contact sheet, the sheet shows every drone; the single views stay linked.
        if (sheet && fn.find("_contact_sheet") == std::string::npos) continue;
        h << "<figure><img src='" << html_escape(fn) << "' alt='" << html_escape(fn) << "'><figcaption>" << html_escape(fn)
          << "</figcaption></figure>\n";
      }
      h << "</div>\n";
    }
  }
  for (const auto& [key, value] : r.items())
    if (!known.count(key))
      h << "<h2>" << html_escape(key) << "</h2>\n<pre>" << html_escape(value.dump(2)) << "</pre>\n";
  h << "<h2>report.json</h2>\n<p><a href='report.json'>report.json</a> holds every figure above and the timings.</p>\n";
  h << "<div id='render-check'></div>\n" << kCheckScript << "\n</body></html>\n";
  const std::string path = (fs::path(out_dir) / "report.html").string();
  std::ofstream out(path);
  if (!(out << h.str())) throw HostError("cannot write '" + path + "'");
  return path;
}

}  // namespace host
