// The batch index: one row and a thumbnail per part, sortable and filterable.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/html.hpp"
#include "geometry/simplify.hpp"
#include "html_text.hpp"
#include "page_style.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using nlohmann::json;
using namespace export_detail;

namespace {

// Whole numbers into path data, a separator only where the grammar needs one.
void append_int(std::string& d, long v) {
  if (!d.empty() && v >= 0 && std::isdigit(static_cast<unsigned char>(d.back()))) d += ' ';
  d += std::to_string(v);
}

// The thumbnail: the sketch scaled so its larger side is `units` whole units, each contour
// simplified again in those units, holes beyond the point budget dropped (smallest first).
std::string thumbnail_svg(const Sketch& sketch, const IndexOptions& options) {
  const Vector2d size = sketch.hi - sketch.lo;
  const double larger = size.maxCoeff();
  if (sketch.empty() || !(larger > 0.0)) return {};
  const double scale = options.thumbnail_units / larger;
  const auto to_units = [&](const Polyline& contour) {
    Polyline p;
    for (const Vector2d& q : contour) {
      p.emplace_back(std::round((q.x() - sketch.lo.x()) * scale),
                     std::round((sketch.hi.y() - q.y()) * scale));
    }
    Polyline unique;
    for (const Vector2d& q : p) {
      if (unique.empty() || q != unique.back()) unique.push_back(q);
    }
    while (unique.size() > 1 && unique.front() == unique.back()) unique.pop_back();
    return simplify_to(unique, 0.5, options.thumbnail_contour_points);
  };
  int budget = options.thumbnail_points;
  const auto path = [&](const Polyline& c) {
    std::string d = "M";
    append_int(d, std::lround(c[0].x()));
    append_int(d, std::lround(c[0].y()));
    if (c.size() > 1) d += 'l';
    for (size_t i = 1; i < c.size(); ++i) {
      append_int(d, std::lround(c[i].x() - c[i - 1].x()));
      append_int(d, std::lround(c[i].y() - c[i - 1].y()));
    }
    budget -= static_cast<int>(c.size());
    return d + "z";
  };
  std::string outer, holes, up, down;
  for (const Polyline& c : sketch.outer) {
    const Polyline p = to_units(c);
    if (!p.empty() && (outer.empty() || static_cast<int>(p.size()) <= budget)) outer += path(p);
  }
  std::vector<const Polyline*> by_size;
  for (const Polyline& c : sketch.holes) by_size.push_back(&c);
  const auto extent = [](const Polyline* c) {
    Vector2d lo = Vector2d::Constant(INFINITY), hi = Vector2d::Constant(-INFINITY);
    for (const Vector2d& p : *c) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return c->empty() ? 0.0 : (hi - lo).squaredNorm();
  };
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](const Polyline* a, const Polyline* b) { return extent(a) > extent(b); });
  for (const Polyline* c : by_size) {
    const Polyline p = to_units(*c);
    if (p.size() < 3 || static_cast<int>(p.size()) > budget) continue;
    holes += path(p);
  }
  for (const Sketch::Bend& bend : sketch.bends) {
    std::string& d = bend.up ? up : down;
    d += 'M';
    append_int(d, std::lround((bend.start.x() - sketch.lo.x()) * scale));
    append_int(d, std::lround((sketch.hi.y() - bend.start.y()) * scale));
    d += 'L';
    append_int(d, std::lround((bend.end.x() - sketch.lo.x()) * scale));
    append_int(d, std::lround((sketch.hi.y() - bend.end.y()) * scale));
  }
  const long w = std::lround(size.x() * scale), h = std::lround(size.y() * scale);
  const double px =
      std::min(options.thumbnail_width_px / (w + 6.0), options.thumbnail_height_px / (h + 6.0));
  std::string svg = fmt::format("<svg viewBox=\"-3 -3 {} {}\" width=\"{}\" height=\"{}\">", w + 6,
                                h + 6, std::lround((w + 6) * px), std::lround((h + 6) * px));
  svg += "<path class=\"o\" d=\"" + outer + holes + "\"/>";
  if (!holes.empty()) svg += "<path class=\"h\" d=\"" + holes + "\"/>";
  if (!up.empty()) svg += "<path class=\"u\" d=\"" + up + "\"/>";
  if (!down.empty()) svg += "<path class=\"d\" d=\"" + down + "\"/>";
  return svg + "</svg>";
}

std::string duration(double seconds) {
  if (seconds < 120.0) return fmt::format("{:.1f} s", seconds);
  const long whole = std::lround(seconds);
  if (whole < 7200) return fmt::format("{} min {:02d} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02d} min", whole / 3600, (whole % 3600) / 60);
}

// Sorting and filtering: rows are reordered in place; data-v holds a numeric cell's value
// ("" for unknown, sorted last either way).
constexpr const char* kIndexScript = R"(<script>
(function () {
  var table = document.getElementById('parts'), body = table.tBodies[0], heads = table.tHead.rows[0].cells;
  var rows = Array.prototype.slice.call(body.rows), sorted = null;
  function column(key) { for (var i = 0; i < heads.length; i++) if (heads[i].getAttribute('data-key') === key) return i; return -1; }
  function value(row, i, text) {
    var cell = row.cells[i], v = cell.getAttribute('data-v');
    if (text) return (v === null ? cell.textContent : v).toLowerCase();
    return v === null || v === '' ? null : parseFloat(v);
  }
  function sort(key, dir) {
    var i = column(key);
    if (i < 0) return;
    var text = heads[i].getAttribute('data-type') === 'text';
    rows.sort(function (a, b) {
      var x = value(a, i, text), y = value(b, i, text);
      if (x === null || y === null) return x === null ? (y === null ? 0 : 1) : -1;
      return (x < y ? -1 : x > y ? 1 : 0) * dir;
    });
    rows.forEach(function (r) { body.appendChild(r); });
    for (var j = 0; j < heads.length; j++) heads[j].removeAttribute('aria-sort');
    heads[i].setAttribute('aria-sort', dir > 0 ? 'ascending' : 'descending');
    sorted = {key: key, dir: dir};
  }
  var status = document.getElementById('status'), search = document.getElementById('search');
  function filter() {
    var s = status.value, q = search.value.toLowerCase();
    rows.forEach(function (r) {
      r.hidden = !((s === '' || r.getAttribute('data-status') === s) && (q === '' || r.textContent.toLowerCase().indexOf(q) >= 0));
    });
  }
  function fromHash() {
    location.hash.replace(/^#/, '').split('&').forEach(function (part) {
      var kv = part.split('='), v = decodeURIComponent(kv[1] || '');
      if (kv[0] === 'sort' && v) sort(v.replace(/^-/, ''), v.charAt(0) === '-' ? -1 : 1);
      if (kv[0] === 'status') status.value = v;
      if (kv[0] === 'q') search.value = v;
    });
    filter();
  }
  for (var j = 0; j < heads.length; j++) {
    if (!heads[j].hasAttribute('data-key')) continue;
    heads[j].addEventListener('click', function () {
      var key = this.getAttribute('data-key');
      sort(key, sorted && sorted.key === key ? -sorted.dir : 1);
    });
  }
  status.addEventListener('change', filter);
  search.addEventListener('input', filter);
  body.addEventListener('click', function (e) {
    var row = e.target.closest('tr');
    if (row && row.getAttribute('data-href') && !e.target.closest('a')) location.href = row.getAttribute('data-href');
  });
  window.addEventListener('hashchange', fromHash);
  document.getElementById('controls').hidden = false;
  fromHash();
})();
</script>
)";

}  // namespace

namespace {

// A numeric cell: data-v holds the value to sort by, "" (and a dash shown) when it is unknown.
std::string number_cell(std::optional<double> v, int decimals) {
  if (!v) return std::string("<td class=\"n\" data-v=\"\">\u2014</td>");
  return fmt::format("<td class=\"n\" data-v=\"{}\">{:.{}f}</td>", short_number(*v, 6), *v,
                     decimals);
}

std::string count_cell(std::optional<int> v) {
  return number_cell(v ? std::optional<double>(*v) : std::nullopt, 0);
}

void write_index_head(std::ostream& out, const std::string& title) {
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << escape_markup(title) << "</title>\n<style>\n"
      << export_detail::kPageStyle
      << "#parts th[data-key]{cursor:pointer;user-select:none}#parts "
         "th[aria-sort=ascending]::after{content:\" \\25B2\"}"
         "#parts th[aria-sort=descending]::after{content:\" \\25BC\"}\n"
         "#parts tr[data-href]{cursor:pointer}#parts tbody tr:hover{background:#f6f8fa}\n"
         "td.thumb{padding:2px 6px}td.thumb "
         "svg{display:block}td.name{min-width:13em;max-width:20em;overflow-wrap:break-word}\n"
         ".o{fill:#e3ebf5;stroke:#222;stroke-width:1.5;fill-rule:evenodd}.h{fill:none;stroke:#"
         "d01c1c;stroke-width:1.2}"
         ".u,.d{fill:none;stroke-width:1.2;stroke-dasharray:6 "
         "3}.u{stroke:#1a9850}.d{stroke:#2166ac}\n"
         ".counts span{margin-right:1em}#controls{margin:1em 0}#controls input{width:18em}\n"
         "dl.facts{display:grid;grid-template-columns:max-content auto;gap:.2em 1em;margin:.5em "
         "0}dl.facts dt{color:#57606a}"
         "dl.facts dd{margin:0}\n</style>\n</head>\n<body>\n";
  out << "<h1>" << escape_markup(title) << "</h1>\n";
}

// The parts counted by their status, and the run's figures: its time, its rate and options.
void write_run_facts(std::ostream& out, const std::vector<IndexRow>& rows,
                     const BatchFacts& facts) {
  int ok = 0, skipped = 0, failed = 0, ran = 0;
  double work = 0.0;
  for (const IndexRow& row : rows) {
    ++(row.status == "ok" ? ok : row.status == "skipped" ? skipped : failed);
    if (row.status != "skipped" && row.seconds > 0.0) ++ran;
    work += row.seconds;
  }
  // Skipped (up to date) is a batch's rerun; an assembly's page is of one run.
  out << "<p class=\"counts\"><strong>" << rows.size() << " parts:</strong> <span class=\"st ok\">"
      << ok << " ok</span>"
      << (facts.run_figures ? fmt::format("<span class=\"st skipped\">{} skipped</span>", skipped)
                            : std::string())
      << "<span class=\"st failed\">" << failed << " failed</span></p>\n<dl class=\"facts\">\n";
  if (facts.run_figures) {
    out << "<dt>elapsed</dt><dd id=\"elapsed\">" << duration(facts.elapsed_seconds)
        << (facts.runs > 1 ? fmt::format(" ({} runs, their times added)", facts.runs)
                           : std::string())
        << "</dd>\n";
    out << "<dt>parts per minute</dt><dd id=\"rate\">"
        << (facts.elapsed_seconds > 0.0 && ran > 0
                ? fmt::format("{:.1f}", ran * 60.0 / facts.elapsed_seconds)
                : "\u2014")
        << (ran > 0 ? fmt::format(" ({} parts run, {} of work)", ran, duration(work))
                    : std::string())
        << "</dd>\n";
    out << "<dt>options</dt><dd id=\"options\"><code>"
        << escape_markup(facts.options.empty() ? "defaults" : facts.options) << "</code></dd>\n";
  }
  out << "</dl>\n";
}

// The parts table's head; `forming` adds the columns of one-step blanks.
void write_parts_head(std::ostream& out, bool forming) {
  out << "<table id=\"parts\">\n<thead><tr><th>blank</th><th data-key=\"name\" "
         "data-type=\"text\">part</th>"
         "<th data-key=\"status\" data-type=\"text\">status</th>"
         "<th data-key=\"quantity\" class=\"n\">qty</th>"
         "<th data-key=\"thickness\" class=\"n\">t mm</th>"
         "<th data-key=\"material\" data-type=\"text\">material</th><th data-key=\"size\" "
         "class=\"n\">size mm</th>"
         "<th data-key=\"area\" class=\"n\">area mm\u00b2</th><th data-key=\"cut\" class=\"n\">cut "
         "mm</th>"
         "<th data-key=\"bends\" class=\"n\">bends</th><th data-key=\"strain_rms\" "
         "class=\"n\">strain rms %</th>"
         "<th data-key=\"strain_max\" class=\"n\">strain max %</th><th data-key=\"thinning\" "
         "class=\"n\">thinning %</th>"
      << (forming ? "<th data-key=\"thickening\" class=\"n\">thickening %</th>"
                    "<th data-key=\"crack\" class=\"n\">crack % area</th>"
                    "<th data-key=\"marginal\" class=\"n\">marginal % area</th>"
                  : "")
      << "<th data-key=\"warnings\" class=\"n\">warnings</th><th data-key=\"seconds\" "
         "class=\"n\">s</th></tr></thead>\n"
         "<tbody>\n";
}

void write_part_row(std::ostream& out, const IndexRow& row, bool forming,
                    const IndexOptions& options) {
  const std::string status = row.status == "ok" || row.status == "skipped" ? row.status : "failed";
  const std::string href = row.link.empty() ? std::string() : escape_markup(url_path(row.link));
  out << "<tr class=\"part\" data-status=\"" << status << "\"";
  if (!href.empty()) out << " data-href=\"" << href << "\"";
  out << "><td class=\"thumb\">" << thumbnail_svg(row.sketch, options)
      << "</td><td class=\"name\">";
  // A long path breaks after a folder's slash, never inside a file name's extension.
  std::string name;
  for (const char c : escape_markup(row.name))
    name += c == '/' ? std::string("/<wbr>") : std::string(1, c);
  if (href.empty()) {
    out << name;
  } else {
    out << "<a href=\"" << href << "\">" << name << "</a>";
  }
  out << "</td><td data-v=\"" << status << "\"><span class=\"st " << status << "\">" << status
      << "</span>";
  if (!row.error.empty() || !row.code.empty()) {
    out << "<div class=\"reason\">";
    if (!row.code.empty()) out << "<code>" << escape_markup(row.code) << "</code> ";
    out << escape_markup(row.error) << "</div>";
  }
  out << "</td>" << count_cell(row.quantity) << number_cell(row.thickness_mm, 2) << "<td data-v=\""
      << escape_markup(row.material) << "\">" << escape_markup(row.material) << "</td>";
  if (row.width_mm && row.height_mm) {
    out << fmt::format("<td class=\"n\" data-v=\"{}\">{:.1f} \u00d7 {:.1f}</td>",
                       short_number(*row.width_mm * *row.height_mm, 3), *row.width_mm,
                       *row.height_mm);
  } else {
    out << number_cell(std::nullopt, 0);
  }
  out << number_cell(row.area_mm2, 1) << number_cell(row.cut_length_mm, 1) << count_cell(row.bends)
      << number_cell(row.strain_rms_percent, 4) << number_cell(row.strain_max_percent, 4)
      << number_cell(row.thinning_max_percent, 4);
  if (forming)
    out << number_cell(row.thickening_max_percent, 2) << number_cell(row.crack_percent, 2)
        << number_cell(row.marginal_percent, 2);
  out << count_cell(row.warnings) << number_cell(row.seconds, 1) << "</tr>\n";
}

// The tables under the parts: the totals per thickness, and the bodies that gave no blank.
void write_totals(std::ostream& out, const BatchFacts& facts) {
  if (!facts.totals.empty()) {
    out << "<h2>Per thickness</h2>\n<table id=\"totals\">\n<thead><tr><th class=\"n\">t "
           "mm</th><th class=\"n\">pieces</th><th class=\"n\">area mm\u00b2</th><th "
           "class=\"n\">mass kg</th></tr></thead>\n<tbody>\n";
    for (const ThicknessTotal& total : facts.totals) {
      out << "<tr>" << number_cell(total.thickness_mm, 2) << count_cell(total.pieces)
          << number_cell(total.area_mm2, 1) << number_cell(total.mass_kg, 3) << "</tr>\n";
    }
    out << "</tbody>\n</table>\n";
  }
  if (!facts.skipped.empty()) {
    out << "<h2>No blank</h2>\n<table id=\"skipped\">\n<thead><tr><th>body</th><th "
           "class=\"n\">qty</th><th>why</th></tr></thead>\n<tbody>\n";
    for (const CutListSkipped& body : facts.skipped) {
      out << "<tr><td>" << escape_markup(body.name) << "</td>" << count_cell(body.quantity)
          << "<td>" << escape_markup(body.reason) << "</td></tr>\n";
    }
    out << "</tbody>\n</table>\n";
  }
}

}  // namespace

void write_batch_index(std::ostream& out, const std::vector<IndexRow>& rows,
                       const BatchFacts& facts, const IndexOptions& options) {
  write_index_head(out, facts.title);
  write_run_facts(out, rows, facts);
  out << "<div id=\"controls\" hidden><label>status <select id=\"status\"><option "
         "value=\"\">all</option>"
         "<option value=\"ok\">ok</option><option value=\"skipped\">skipped</option>"
         "<option value=\"failed\">failed</option></select></label> "
         "<label>find <input id=\"search\" type=\"search\" placeholder=\"part name or "
         "message\"></label></div>\n";
  // Forming columns only where a one-step blank needs them.
  const bool forming = std::any_of(rows.begin(), rows.end(), [](const IndexRow& row) {
    return row.thickening_max_percent || row.crack_percent || row.marginal_percent;
  });
  write_parts_head(out, forming);
  for (const IndexRow& row : rows) write_part_row(out, row, forming, options);
  out << "</tbody>\n</table>\n"
      << "<p class=\"muted\">Click a column's head to sort, a row to open the part's page. "
         "Thumbnails are simplified; "
         "the DXF is what to cut.</p>\n";
  write_totals(out, facts);
  out << kIndexScript << "</body>\n</html>\n";
}

void write_batch_index(const fs::path& path, const std::vector<IndexRow>& rows,
                       const BatchFacts& facts, const IndexOptions& options) {
  write_file_atomically(path,
                        [&](std::ostream& out) { write_batch_index(out, rows, facts, options); });
}

}  // namespace blankflat
