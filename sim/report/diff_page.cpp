#include "sim/report/diff_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "sim/report/html.hpp"
#include "sim/report/run_pages.hpp"
#include "sim/report/site_writer.hpp"

namespace occloop::report {
namespace {

using Json = nlohmann::json;

struct Metric {
  std::string name;
  std::function<std::optional<double>(const Json&)> get;
  int better = 0;  // +1: higher is better, -1: lower, 0: neither
};
// What identifies an item (a row, a case) and the texts shown beside its metrics (a status).
struct ItemSpec {
  std::function<std::string(const Json&)> key;
  std::vector<Metric> metrics;
  std::vector<std::string> texts;
};

constexpr std::size_t kMaxCases = 300;
constexpr double kSame = 1e-12;

Metric field(const std::string& name, int better) {
  return {name, [name](const Json& j) { return numberOf(j.value(name, Json())); }, better};
}
Metric atHorizon(const std::string& name, const std::string& label, int index, int better) {
  return {label, [name, index](const Json& j) -> std::optional<double> {
            const Json v = j.value(name, Json::array());
            if (!v.is_array() || v.empty()) return std::nullopt;
            const std::size_t i = index < 0 ? v.size() - 1 : static_cast<std::size_t>(index);
            return i < v.size() ? numberOf(v[i]) : std::nullopt;
          },
          better};
}
std::function<std::string(const Json&)> keyOf(std::vector<std::string> fields) {
  return [fields](const Json& j) {
    std::string k;
    for (const auto& f : fields) k += (k.empty() ? "" : " · ") + (j.contains(f) && j[f].is_string() ? j[f].get<std::string>() : j.value(f, Json()).dump());
    return k;
  };
}

ItemSpec rowSpec(RunKind kind) {
  ItemSpec s{keyOf({"row"}), {}, {}};
  if (kind == RunKind::OpenLoop) {
    for (const char* m : {"l2_m", "collision_stp3", "collision_occupancy"}) {
      for (int h = 0; h < 3; ++h) s.metrics.push_back(atHorizon(m, fmt::format("{} {} s", m, h + 1), h, -1));
    }
  } else if (kind == RunKind::ClosedLoop) {
    s.metrics = {field("score", 1), field("progress_ratio", 1), field("route_completion", 1), field("at_fault_episodes", -1)};
  } else if (kind == RunKind::Regression) {
    s.metrics = {field("passed", 1), field("failed", -1), field("errors", -1), field("mean_score", 1)};
  } else {
    s.key = keyOf({"variant", "row"});
  }
  return s;
}

ItemSpec caseSpec(RunKind kind) {
  if (kind == RunKind::OpenLoop) {
    return {keyOf({"row", "sample"}),
            {atHorizon("l2", "L2 at 3 s", -1, -1), atHorizon("col_stp3", "collision (ST-P3) at 3 s", -1, -1),
             atHorizon("col_occ", "collision (occupancy) at 3 s", -1, -1)},
            {}};
  }
  if (kind == RunKind::ClosedLoop) return {keyOf({"row", "episode"}), {field("score", 1), field("progress_ratio", 1)}, {"end_reason"}};
  const Metric score{"score", [](const Json& j) { return numberOf(j.value("metrics", Json::object()).value("score", Json())); }, 1};
  return {keyOf({"row", "case"}), {score}, {"status"}};
}

// The items of both runs by key, in A's order then B's new ones.
std::vector<std::pair<const Json*, const Json*>> pairUp(const Json& a, const Json& b, const ItemSpec& spec) {
  std::vector<std::pair<const Json*, const Json*>> out;
  std::map<std::string, std::size_t> at;
  for (const auto& j : a) {
    at[spec.key(j)] = out.size();
    out.emplace_back(&j, nullptr);
  }
  for (const auto& j : b) {
    const auto it = at.find(spec.key(j));
    if (it != at.end()) out[it->second].second = &j;
    else out.emplace_back(nullptr, &j);
  }
  return out;
}

std::string deltaCell(const std::optional<double>& a, const std::optional<double>& b, int better) {
  if (!a || !b) return "–";
  const double d = *b - *a;
  const std::string cls = std::abs(d) <= kSame || better == 0 ? "" : (d * better > 0 ? "delta-better" : "delta-worse");
  return fmt::format("<span class=\"{}\">{:+.4f}</span>", cls, d);
}

// Max |B - A| over the metrics, +inf where a text or the presence changed, 0 where nothing did.
double change(const Json* a, const Json* b, const ItemSpec& spec) {
  if (!a || !b) return INFINITY;
  double most = 0;
  for (const auto& t : spec.texts) {
    if (a->value(t, Json()) != b->value(t, Json())) return INFINITY;
  }
  for (const auto& m : spec.metrics) {
    const auto x = m.get(*a), y = m.get(*b);
    if (x.has_value() != y.has_value()) return INFINITY;
    if (x) most = std::max(most, std::abs(*y - *x));
  }
  return most;
}

std::string itemTable(const std::vector<std::pair<const Json*, const Json*>>& items, const ItemSpec& spec) {
  Table t;
  t.head = {"item"};
  for (const auto& x : spec.texts) t.head.push_back(escapeHtml(x) + " (A → B)");
  for (const auto& m : spec.metrics) {
    for (const char* part : {" A", " B", " B − A"}) t.head.push_back(escapeHtml(m.name) + part);
  }
  for (const auto& [a, b] : items) {
    const Json& any = a ? *a : *b;
    std::vector<std::string> cells = {escapeHtml(spec.key(any)) + (a ? "" : " (only in B)") + (b ? "" : " (only in A)")};
    for (const auto& x : spec.texts) {
      const auto text = [&](const Json* j) -> std::string {
        if (!j || !j->contains(x)) return "–";
        const Json& v = (*j)[x];
        return escapeHtml(v.is_string() ? v.get<std::string>() : v.dump());
      };
      cells.push_back(text(a) + " → " + text(b));
    }
    for (const auto& m : spec.metrics) {
      const auto x = a ? m.get(*a) : std::nullopt, y = b ? m.get(*b) : std::nullopt;
      cells.push_back(x ? number(*x, 4) : "–");
      cells.push_back(y ? number(*y, 4) : "–");
      cells.push_back(deltaCell(x, y, m.better));
    }
    t.rows.push_back(std::move(cells));
  }
  return tableHtml(t);
}

std::string configDiff(const ResultsRun& a, const ResultsRun& b) {
  if (a.config_text == b.config_text) return "<p>The resolved configs are identical.</p>\n";
  const auto lines = [](const std::string& text) {
    std::multiset<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.insert(l);
    return out;
  };
  const auto la = lines(a.config_text), lb = lines(b.config_text);
  std::string only_a, only_b;
  for (const auto& l : la) if (!lb.count(l)) only_a += "- " + l + "\n";
  for (const auto& l : lb) if (!la.count(l)) only_b += "+ " + l + "\n";
  return "<p>The resolved configs differ. Lines only in A (-) and only in B (+):</p>\n<pre>" + escapeHtml(only_a + only_b) + "</pre>\n";
}

std::string rowsSection(const ResultsRun& a, const ResultsRun& b) {
  ItemSpec spec = rowSpec(a.kind);
  const Json ra = a.summary.is_object() ? a.summary.value("rows", Json::array()) : a.summary;
  const Json rb = b.summary.is_object() ? b.summary.value("rows", Json::array()) : b.summary;
  if (a.kind == RunKind::Sweep) {
    for (const auto& e : ra) {
      for (const auto& [k, v] : e.items()) {
        const std::string& name = k;  // a structured binding cannot be captured (C++20 as clang 14 reads it)
        const bool known = std::any_of(spec.metrics.begin(), spec.metrics.end(), [&](const Metric& m) { return m.name == name; });
        if (v.is_number() && !known) spec.metrics.push_back(field(name, 0));
      }
    }
  }
  return "<h2>Rows</h2>\n" + itemTable(pairUp(ra, rb, spec), spec);
}

std::string casesSection(const ResultsRun& a, const ResultsRun& b) {
  if (a.kind == RunKind::Sweep) return "";
  const ItemSpec spec = caseSpec(a.kind);
  const Json la(a.lines), lb(b.lines);  // kept alive: the pairs point into them
  const auto items = pairUp(la, lb, spec);
  std::vector<std::pair<double, std::size_t>> changed;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double c = change(items[i].first, items[i].second, spec);
    if (c > kSame) changed.emplace_back(c, i);
  }
  std::stable_sort(changed.begin(), changed.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::string html = fmt::format("<h2>Cases</h2>\n<p>{} of {} cases changed{}.</p>\n", changed.size(), items.size(),
                                 changed.size() > kMaxCases ? fmt::format(" (the {} largest changes shown)", kMaxCases) : "");
  if (changed.empty()) return html;
  std::vector<std::pair<const Json*, const Json*>> shown;
  for (std::size_t i = 0; i < changed.size() && i < kMaxCases; ++i) shown.push_back(items[changed[i].second]);
  return html + itemTable(shown, spec);
}

}  // namespace

std::string diffPage(const ResultsRun& a, const ResultsRun& b) {
  const std::string page = "diff.html";
  std::string body = fmt::format("<p>A: {} · B: {} ({}). Green: B better than A, red: worse.</p>\n",
                                 link(runPagePath(a), a.title + " (" + a.dir.string() + ")"),
                                 link(runPagePath(b), b.title + " (" + b.dir.string() + ")"), escapeHtml(runKindName(a.kind)));
  body += "<h2>Configuration</h2>\n" + configDiff(a, b) + rowsSection(a, b) + casesSection(a, b);
  return pageHtml("What changed: " + a.title + " → " + b.title, "", "diff", body);
}

}  // namespace occloop::report
