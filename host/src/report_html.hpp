#pragma once
// report.html beside report.json: one page a browser opens to see the whole shoot — the
// summary, the top view, the plots, the shots and contact sheets and the videos, all
// referenced by relative path so the folder can be moved or served as is.
#include <string>

#include <nlohmann/json.hpp>

namespace host {

// Writes out_dir/report.html from a run's report.json contents; returns its path. Sections
// the page does not know (added to report.json later) are shown as formatted JSON, so no
// result is ever missing from the page. Throws HostError if the file cannot be written.
std::string write_report_html(const nlohmann::json& report, const std::string& out_dir);

// HTML-escapes text.
std::string html_escape(const std::string& s);

}  // namespace host
