#include "dem/failure_dump.hpp"

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace shearagg::dem {

bool write_failure_dump(const std::string& path, const FailureState& s, const Units& u) {
  nlohmann::json d;
  d["message"] = s.message;
  d["time"] = s.time * u.time;
  d["steps"] = s.steps;
  d["rejected"] = s.rejected;
  d["positions"] = nlohmann::json::array();
  if (s.positions)
    for (const auto& p : *s.positions) d["positions"].push_back({p.x() * u.length, p.y() * u.length, p.z() * u.length});
  d["contacts"] = nlohmann::json::array();
  if (s.contacts)
    for (const auto& c : s.contacts->pairs()) d["contacts"].push_back({c.a, c.b});
  d["units"] = {{"time", "s"}, {"positions", "m"}};
  try {
    write_text_atomically(path, d.dump(1) + "\n");
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace shearagg::dem
