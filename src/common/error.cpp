#include "src/common/error.hpp"

#include <cstdio>

namespace cosim::app {

std::string ErrorContext::prefix() const {
  // Built with append() only: GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
  std::string p;
  if (!file.empty()) {
    p.append(file);
    if (line > 0) p.append(":").append(std::to_string(line));
    if (line > 0 && column > 0) p.append(":").append(std::to_string(column));
    p.append(": ");
  }
  if (!key.empty()) p.append(key).append(": ");
  std::string run;
  auto part = [&run](const std::string& text) { run.append(run.empty() ? "" : ", ").append(text); };
  if (!body.empty()) part("body " + body);
  if (step >= 0) part("step " + std::to_string(step));
  if (time_s >= 0.0) {
    char t[48];
    std::snprintf(t, sizeof t, "t = %.9g s", time_s);
    part(t);
  }
  if (!run.empty()) p.append(run).append(": ");
  return p;
}

std::string one_line(const std::string& text, std::size_t max_chars) {
  std::string s = text.size() > max_chars ? text.substr(0, max_chars) + "..." : text;
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return s;
}

Error::Error(ErrorContext context, std::string message)
    : std::runtime_error(one_line(context.prefix() + message)),
      context_(std::move(context)),
      message_(std::move(message)) {}

}  // namespace cosim::app
