#include "nadc/scenario/robot_set.hpp"

#include <algorithm>
#include <charconv>
#include <string_view>

namespace nadc {

namespace {

std::optional<std::uint32_t> parseId(std::string_view s) {
  std::uint32_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  if (v < 1 || v > kMaxRobotId) return std::nullopt;
  return v;
}

/// 'text' (built by append, not "'" + string: GCC 12's false -Wrestrict).
std::string quoted(std::string_view text) {
  std::string q(1, '\'');
  q.append(text).push_back('\'');
  return q;
}

}  // namespace

std::optional<std::vector<std::uint32_t>> parseRobotSet(const std::string& text,
                                                        std::size_t max_count, std::string& why) {
  std::vector<std::uint32_t> ids;
  std::string_view rest(text);
  if (rest.empty()) {
    why = "the robot set is empty";
    return std::nullopt;
  }
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view part = rest.substr(0, comma);
    const std::size_t dash = part.find('-');
    const auto first = parseId(part.substr(0, dash));
    const auto last = dash == std::string_view::npos ? first : parseId(part.substr(dash + 1));
    if (!first || !last) {
      why = quoted(part) + " is not a robot id or a range a-b of ids (1 to " +
            std::to_string(kMaxRobotId) + ")";
      return std::nullopt;
    }
    if (*last < *first) {
      why = quoted(part) + " is a range that ends before it starts";
      return std::nullopt;
    }
    if (ids.size() + (*last - *first) >= max_count) {
      why = quoted(text) + " has more than " + std::to_string(max_count) +
            " robots (the fleet limit)";
      return std::nullopt;
    }
    for (std::uint32_t id = *first; id <= *last; ++id) ids.push_back(id);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end()) {
    why = "robot " + std::to_string(*dup) + " is in " + quoted(text) + " more than once";
    return std::nullopt;
  }
  return ids;
}

std::string formatRobotSet(const std::vector<std::uint32_t>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[i]);
    if (j > i) {
      out += j == i + 1 ? ',' : '-';
      out += std::to_string(ids[j]);
    }
    i = j + 1;
  }
  return out;
}

std::optional<std::size_t> robotIndex(const std::vector<std::uint32_t>& ids, std::uint32_t id) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  if (it == ids.end() || *it != id) return std::nullopt;
  return static_cast<std::size_t>(it - ids.begin());
}

std::string participantName(const std::string& role, const std::vector<std::uint32_t>& ids) {
  std::string name = role;
  name += '_';
  name += ids.size() == 1 ? formatRobotSet(ids) : std::to_string(ids.front()) + '+';
  return name;
}

std::optional<Shard> parseShard(const std::string& text, std::string& why) {
  const std::size_t slash = text.find('/');
  std::uint32_t index = 0, count = 0;
  const auto number = [](std::string_view s, std::uint32_t& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  };
  const std::string_view all(text);
  if (slash == std::string::npos || !number(all.substr(0, slash), index) ||
      !number(all.substr(slash + 1), count)) {
    why = quoted(text) + " is not I/N (shard I of N, e.g. 0/2)";
    return std::nullopt;
  }
  if (count < 1 || count > kMaxShards) {
    why = quoted(text) + ": N must be 1 to " + std::to_string(kMaxShards);
    return std::nullopt;
  }
  if (index >= count) {
    why = quoted(text) + ": the shard index I must be below N (0 to " + std::to_string(count - 1) +
          ")";
    return std::nullopt;
  }
  return Shard{index, count};
}

}  // namespace nadc
