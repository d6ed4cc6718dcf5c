// The schema as documentation: one markdown table row per key (`cosim scene-schema`,
// the README's scene file reference).
#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"

namespace cosim::app {

using scene_detail::range_text;

std::string scene_schema_markdown() {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) {
      if (c == '|')
        out += "\\|";
      else if (c == '\n')
        out += ' ';
      else
        out += c;
    }
    return out;
  };
  std::string md =
      "| key | type | unit | default | range / values | required | description |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const SchemaEntry& e : scene_schema()) {
    std::string type = to_string(e.type);
    std::string range = range_text(e);
    if (e.type == SchemaType::Enum) {
      std::vector<std::string> quoted;
      for (const auto& v : e.enum_values) quoted.push_back("`" + v + "`");
      range = join(quoted, " | ");
    }
    if (!e.extensions.empty()) range = join(e.extensions, ", ");
    if (e.nonzero) range = range.empty() ? "nonzero" : range + ", nonzero";
    if (e.type == SchemaType::Levels) range = "t_s >= 0, increasing";
    std::string doc = e.doc;
    if (!e.only_for.empty()) doc += "; " + e.only_for + " only";
    if (e.required_for == e.only_for && !e.only_for.empty())
      doc += ", required there";
    else if (!e.required_for.empty())
      doc += "; required for " + e.required_for;
    if (!e.one_of.empty())
      doc += std::string(e.one_of_required ? "; exactly one of " : "; at most one of ") + join(e.one_of);
    std::string def = e.default_doc.empty() ? e.default_value : e.default_doc;
    if (def == "{}" || def == "[]")
      def = "`" + def + "`";
    else if (!def.empty() && e.default_doc.empty())
      def = "`" + def + "`";
    md += "| `" + cell(e.path) + "` | " + cell(type) + " | " + cell(e.unit) + " | " + cell(def) + " | " + cell(range) +
          " | " + (e.required ? "yes" : "") + " | " + cell(doc) + " |\n";
  }
  return md;
}

}  // namespace cosim::app
