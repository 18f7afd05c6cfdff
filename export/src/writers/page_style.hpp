#pragma once
// The style sheet of every HTML page export/ writes: system fonts only, nothing fetched.

namespace blankflat::export_detail {

inline constexpr const char* kPageStyle =
    R"(body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:1.5em;color:#1d1d1f;background:#fff}
h1{font-size:1.5em;margin:0 0 .3em}h2{font-size:1.15em;margin:1.6em 0 .5em}
table{border-collapse:collapse;font-size:.88em}th,td{padding:.25em .45em;border-bottom:1px solid #ddd;text-align:left;vertical-align:middle}
td.n,th.n{text-align:right;font-variant-numeric:tabular-nums}td.n{white-space:nowrap}th{background:#f3f4f6}
.st{font-weight:600}.st.ok{color:#1a7f37}.st.skipped{color:#57606a}.st.failed{color:#c62828}
.reason{color:#c62828;font-size:.85em;min-width:12em;max-width:36em}code{background:#f3f4f6;padding:0 .2em}
.muted{color:#57606a}
)";

}  // namespace blankflat::export_detail
