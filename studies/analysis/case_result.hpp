#pragma once
// What one case produces, independent of the solver: scalars for the summary table, curves, energy
// release rate by each route, and fields. The result store writes it; reports and calibration read it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace toughness::studies {

struct Column {
  std::string name;
  std::string unit;  ///< SI unit symbol, "1" for dimensionless, "" for labels/indices
  std::vector<double> values;
};

struct CaseResult {
  std::string id;
  std::size_t index = 0;
  std::string status = "done";  ///< "done" or "failed"
  std::string message;          ///< why it failed
  nlohmann::json parameters;
  double wall_time = 0.0;    ///< seconds
  double peak_memory = 0.0;  ///< peak resident memory while the case ran [bytes] (campaign/case_memory.hpp)
  nlohmann::json summary = nlohmann::json::object();  ///< name -> number (SI), one summary row
  nlohmann::json units = nlohmann::json::object();    ///< name -> unit of the summary entries
  nlohmann::json solver_stats = nlohmann::json::object();
  std::vector<Column> curves;  ///< load path: load factor, load-point displacement, reaction, energy, crack length
  std::vector<Column> err;     ///< energy release rate versus crack length, one column per route
  std::vector<Column> solves;  ///< the individual equilibrium solves behind err
  std::vector<Column> fields;  ///< per brick / per interface arrays
  std::vector<Column> events;  ///< failure and instability events of a load ramp, one row each

  void set(const std::string& name, double value, const std::string& unit) {
    summary[name] = value;
    units[name] = unit;
  }
};

}  // namespace toughness::studies
