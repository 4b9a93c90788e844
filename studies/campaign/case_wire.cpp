#include "campaign/case_wire.hpp"

#include <cstring>

namespace toughness::studies {

using nlohmann::json;

namespace {

/// A column as {name, unit, values}: the values as one binary string of native doubles.
json column_to_json(const Column& c) {
  std::vector<std::uint8_t> raw(c.values.size() * sizeof(double));
  if (!raw.empty()) std::memcpy(raw.data(), c.values.data(), raw.size());
  return {{"name", c.name}, {"unit", c.unit}, {"values", json::binary(std::move(raw))}};
}

Column column_from_json(const json& j) {
  Column c{j.at("name").get<std::string>(), j.at("unit").get<std::string>(), {}};
  const auto& raw = j.at("values").get_binary();
  if (raw.size() % sizeof(double) != 0) throw WireError("a column's values are not whole doubles");
  c.values.resize(raw.size() / sizeof(double));
  if (!raw.empty()) std::memcpy(c.values.data(), raw.data(), raw.size());
  return c;
}

json columns_to_json(const std::vector<Column>& cols) {
  json out = json::array();
  for (const auto& c : cols) out.push_back(column_to_json(c));
  return out;
}

std::vector<Column> columns_from_json(const json& j) {
  std::vector<Column> out;
  for (const auto& c : j) out.push_back(column_from_json(c));
  return out;
}

json decode(const Bytes& bytes) {
  try {
    return json::from_msgpack(bytes);
  } catch (const json::exception& e) {
    throw WireError(std::string("undecodable message: ") + e.what());
  }
}

}  // namespace

Bytes encode_case(const CaseSpec& c, std::uint64_t tag) {
  return json::to_msgpack(json{{"tag", tag}, {"index", c.index}, {"id", c.id}, {"parameters", c.parameters}});
}

CaseSpec decode_case(const Bytes& bytes, std::uint64_t& tag) {
  const json j = decode(bytes);
  try {
    CaseSpec c;
    tag = j.at("tag").get<std::uint64_t>();
    c.index = j.at("index").get<std::size_t>();
    c.id = j.at("id").get<std::string>();
    c.parameters = j.at("parameters");
    return c;
  } catch (const json::exception& e) {
    throw WireError(std::string("not a case message: ") + e.what());
  }
}

Bytes encode_result(const CaseResult& r, std::uint64_t tag, double solve_seconds) {
  return json::to_msgpack(json{{"tag", tag},
                               {"solve_seconds", solve_seconds},
                               {"id", r.id},
                               {"index", r.index},
                               {"status", r.status},
                               {"message", r.message},
                               {"parameters", r.parameters},
                               {"wall_time", r.wall_time},
                               {"peak_memory", r.peak_memory},
                               {"summary", r.summary},
                               {"units", r.units},
                               {"solver_stats", r.solver_stats},
                               {"curves", columns_to_json(r.curves)},
                               {"err", columns_to_json(r.err)},
                               {"solves", columns_to_json(r.solves)},
                               {"fields", columns_to_json(r.fields)},
                               {"events", columns_to_json(r.events)}});
}

CaseResult decode_result(const Bytes& bytes, std::uint64_t& tag, double& solve_seconds) {
  const json j = decode(bytes);
  try {
    CaseResult r;
    tag = j.at("tag").get<std::uint64_t>();
    solve_seconds = j.at("solve_seconds").get<double>();
    r.id = j.at("id").get<std::string>();
    r.index = j.at("index").get<std::size_t>();
    r.status = j.at("status").get<std::string>();
    r.message = j.at("message").get<std::string>();
    r.parameters = j.at("parameters");
    r.wall_time = j.at("wall_time").get<double>();
    r.peak_memory = j.at("peak_memory").get<double>();
    r.summary = j.at("summary");
    r.units = j.at("units");
    r.solver_stats = j.at("solver_stats");
    r.curves = columns_from_json(j.at("curves"));
    r.err = columns_from_json(j.at("err"));
    r.solves = columns_from_json(j.at("solves"));
    r.fields = columns_from_json(j.at("fields"));
    r.events = columns_from_json(j.at("events"));
    return r;
  } catch (const json::exception& e) {
    throw WireError(std::string("not a result message: ") + e.what());
  }
}

}  // namespace toughness::studies
