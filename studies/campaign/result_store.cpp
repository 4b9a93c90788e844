#include "campaign/result_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "campaign/h5.hpp"
#include "campaign/provenance.hpp"
#include "toughness/build_info.hpp"

namespace toughness::studies {

namespace fs = std::filesystem;
using nlohmann::json;

void fsync_path(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError(p + ": cannot open to sync: " + std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int err = errno;
  if (::close(fd) != 0 || !synced) throw WriteError(p + ": cannot sync: " + std::strerror(synced ? errno : err));
}

namespace {

/// The system's reason for a failed write, when it is one a user can act on; "" otherwise.
std::string write_reason(int err) {
  if (err == ENOSPC || err == EFBIG || err == EDQUOT || err == EIO || err == EROFS)
    return std::string(" (") + std::strerror(err) + ")";
  return "";
}

}  // namespace

void check_room(const std::string& path, std::uintmax_t bytes) {
  const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  const auto space = fs::space(parent, ec);
  rlimit limit{};
  const bool limited = ::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY;
  auto mb = [](double b) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f MB", b / 1e6);
    return std::string(buf);
  };
  if (!ec && space.available < bytes)
    throw WriteError(path + ": cannot write: needs about " + mb(static_cast<double>(bytes)) + ", " +
                     mb(static_cast<double>(space.available)) + " free on its file system");
  if (limited && limit.rlim_cur < bytes)
    throw WriteError(path + ": cannot write: needs about " + mb(static_cast<double>(bytes)) +
                     ", more than the file size limit (ulimit -f) of " + mb(static_cast<double>(limit.rlim_cur)));
}

void write_file_atomically(const std::string& path, const std::string& tmp, const std::function<void(hid_t)>& fill,
                           const std::string& copy_of) {
  errno = 0;
  try {
    if (!copy_of.empty()) fs::copy_file(copy_of, tmp, fs::copy_options::overwrite_existing);
    h5::Handle f = copy_of.empty() ? h5::create_file(tmp) : h5::open_file_write(tmp);
    fill(f);
    h5::close_file(f, tmp);
    fsync_path(tmp);
    fs::rename(tmp, path);
  } catch (const std::exception& e) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw WriteError(path + ": cannot write: " + e.what() + write_reason(err));
  }
}

StoreLock::StoreLock(const std::string& results_path) {
  const std::string lock_path = results_path + ".lock";
  const fs::path parent = fs::path(results_path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(lock_path + ": cannot create the lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw WriteError(lock_path + ": cannot lock: " + std::strerror(err));
    const std::string holder = n > 0 ? " (pid " + std::string(pid, static_cast<std::size_t>(n)) + ")" : "";
    throw StoreBusy(results_path + ": in use by another toughness process" + holder +
                    "; wait for it to finish or choose another -o");
  }
  const std::string me = std::to_string(::getpid());
  // the holder's pid is only for the other process's message: failing to record it is harmless
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

namespace {

/// The 16-hex-digit FNV-1a digest of what a part stores in its /case group: the attributes (but "digest"
/// and "complete") and every dataset's name, unit and values, in a fixed order. Read back from the file,
/// so writing and verifying share it. Without `with_run`, what differs between two runs of one case is
/// left out (wall time, solver statistics with their timings, toolkit version): the digest of its
/// results. Throws when the group cannot be read.
std::string digest_of(hid_t g, bool with_run) {
  std::string text;
  for (const char* k : {"id", "status", "message", "parameters", "summary", "units", "solver_stats", "model_version",
                        "toolkit_version"})
    if (with_run || (std::string_view(k) != "solver_stats" && std::string_view(k) != "toolkit_version"))
      text += std::string(k) + '=' + h5::read_attr_string(g, k).value_or("") + '\n';
  for (const char* k : {"index", "wall_time", "peak_memory"}) {
    if (!with_run && std::string_view(k) != "index") continue;
    const auto read = h5::read_attr_double(g, k);
    if (!read && std::string_view(k) == "peak_memory") continue;  // parts written before it was measured
    const double v = read.value_or(std::nan(""));
    text.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  for (const char* grp : {"curves", "err", "solves", "fields", "events"}) {
    if (!h5::exists(g, grp)) continue;
    h5::Handle sub = h5::open_group(g, grp);
    H5G_info_t info;
    h5::check_status(H5Gget_info(sub, &info), std::string("listing ") + grp);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      char name[256] = {0};
      H5Lget_name_by_idx(sub, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
      const std::vector<double> v = h5::read_doubles(sub, name);
      h5::Handle d(h5::check(H5Dopen2(sub, name, H5P_DEFAULT), std::string("opening ") + name));
      text += std::string(grp) + '/' + name + '[' + h5::read_attr_string(d, "unit").value_or("") + ']';
      text.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
    }
  }
  return hash_hex(text);
}

std::string part_digest(hid_t g) { return digest_of(g, true); }

void write_columns(hid_t parent, const std::string& group, const std::vector<Column>& cols) {
  h5::Handle g = h5::create_group(parent, group);
  for (const auto& c : cols) h5::write_doubles(g, c.name, c.values, c.unit);
}

std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string column_of_pointer(const std::string& ptr) {
  std::string s = ptr.substr(1);
  for (char& c : s)
    if (c == '/') c = '.';
  return s;
}

/// One column of the summary table.
struct SummaryColumn {
  std::string name;
  enum Type { text, real, integer } type;
  std::string unit;
  std::size_t width = 1;  ///< bytes, for text (with the terminating NUL)
  std::size_t offset = 0;
};

const std::vector<std::string>& preferred_order() {
  static const std::vector<std::string> order{
      "crack_length",     "a_over_w",   "width",         "height",         "thickness",     "overlap",  "opening",
      "reaction",         "compliance", "strain_energy", "crack_length_G", "crack_advance", "G_energy", "G_compliance",
      "G_compliance_fit", "n_bricks",   "n_interfaces"};
  return order;
}

/// A JSON-object attribute of a part; {} when it is absent, not JSON or not an object, so that a
/// damaged value never stops an assembly.
json stored_object(hid_t g, const char* name) {
  json v = json::parse(h5::read_attr_string(g, name).value_or("{}"), nullptr, false);
  return v.is_object() ? v : json::object();
}

struct Row {
  json part;  ///< attributes of the part's /case group
  std::size_t index;
  std::string file;  ///< the part
};

}  // namespace

ResultStore::ResultStore(std::string path) : path_(std::move(path)), lock_(path_) {
  const fs::path parent = fs::path(path_).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  fs::create_directories(parts_dir());
  for (const auto& e : fs::directory_iterator(parts_dir()))
    if (e.path().extension() == ".tmp") fs::remove(e.path());
  for (const auto& e : fs::directory_iterator(parent.empty() ? fs::path(".") : parent)) {
    const auto name = e.path().filename().string();
    const auto base = fs::path(path_).filename().string() + ".assembling.";
    if (name.rfind(base, 0) == 0) fs::remove(e.path());
  }
}

namespace {

/// The part at `path` opened for reading when it is complete and its digest matches what it stores (a
/// part written before digests were kept is taken as it is); an invalid handle with the reason in `why`
/// otherwise: unreadable, incomplete, not the part of a case, or damaged.
h5::Handle open_verified_part(const std::string& path, std::string& why) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::try_open_file_read(path);
  if (!f.valid() || !h5::exists(f, "case")) return why = "not a readable part file", h5::Handle();
  try {
    h5::Handle g = h5::open_group(f, "case");
    if (h5::read_attr_double(g, "complete").value_or(0.0) != 1.0) return why = "incomplete", h5::Handle();
    const auto stored = h5::read_attr_string(g, "digest");
    if (stored && *stored != part_digest(g)) return why = "its contents do not match their digest", h5::Handle();
  } catch (const std::exception& e) {
    return why = e.what(), h5::Handle();
  }
  return f;
}

void warn_damaged(const std::string& id, const std::string& why, const char* action) {
  std::fprintf(stderr, "warning: case %s: its stored part is damaged (%s); %s\n", id.c_str(), why.c_str(), action);
}

}  // namespace

std::map<std::string, std::string> ResultStore::recorded() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(parts_dir())) {
    if (e.path().extension() != ".h5") continue;
    std::string why;
    h5::Handle f = open_verified_part(e.path().string(), why);
    if (!f.valid()) {  // removed, so that the case runs again and its new part can take the name
      warn_damaged(e.path().stem().string(), why, "it is removed and the case runs again");
      std::error_code ec;
      fs::remove_all(e.path(), ec);
      continue;
    }
    h5::Handle g = h5::open_group(f, "case");
    const auto id = h5::read_attr_string(g, "id");
    const auto status = h5::read_attr_string(g, "status");
    if (id && status && h5::read_attr_double(g, "complete").value_or(0.0) == 1.0) out[*id] = *status;
  }
  return out;
}

std::optional<CaseResult> ResultStore::read_part(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const std::string path = (fs::path(parts_dir()) / (id + ".h5")).string();
  std::string why;
  h5::Handle f = open_verified_part(path, why);
  if (!f.valid()) {
    std::error_code ec;
    if (fs::exists(path, ec)) warn_damaged(id, why, "the case is solved again");
    return std::nullopt;
  }
  h5::Handle g = h5::open_group(f, "case");
  CaseResult r;
  r.id = h5::read_attr_string(g, "id").value_or("");
  r.status = h5::read_attr_string(g, "status").value_or("failed");
  r.message = h5::read_attr_string(g, "message").value_or("");
  r.parameters = json::parse(h5::read_attr_string(g, "parameters").value_or("{}"));
  r.summary = json::parse(h5::read_attr_string(g, "summary").value_or("{}"));
  r.units = json::parse(h5::read_attr_string(g, "units").value_or("{}"));
  r.wall_time = h5::read_attr_double(g, "wall_time").value_or(0.0);
  r.peak_memory = h5::read_attr_double(g, "peak_memory").value_or(0.0);
  if (!h5::exists(g, "curves")) return r;
  h5::Handle curves = h5::open_group(g, "curves");
  H5G_info_t info;
  h5::check_status(H5Gget_info(curves, &info), "listing the curves of " + id);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256];
    H5Lget_name_by_idx(curves, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    r.curves.push_back({name, "", h5::read_doubles(curves, name)});
  }
  return r;
}

void ResultStore::forget(const std::string& id) {
  std::lock_guard lock(mutex_);
  fs::remove(fs::path(parts_dir()) / (id + ".h5"));
}

ImportOutcome ResultStore::import_case(const std::string& results_file, const std::string& id) {
  std::lock_guard lock(mutex_);
  h5::QuietErrors quiet;
  h5::Handle src = h5::open_file_read(results_file);
  h5::Handle cases = h5::open_group(src, "cases");
  h5::Handle g = h5::open_group(cases, id);
  const std::string final_path = (fs::path(parts_dir()) / (id + ".h5")).string();
  std::string why;
  if (h5::Handle have = open_verified_part(final_path, why); have.valid()) {
    h5::Handle hg = h5::open_group(have, "case");
    return digest_of(hg, false) == digest_of(g, false) ? ImportOutcome::identical : ImportOutcome::different;
  }
  write_file_atomically(final_path, final_path + ".tmp", [&](hid_t f) {
    h5::check_status(H5Ocopy(cases, id.c_str(), f, "case", H5P_DEFAULT, H5P_DEFAULT), "copying case " + id);
  });
  if (!open_verified_part(final_path, why).valid()) {
    fs::remove(final_path);
    throw std::runtime_error(results_file + ": case " + id + " does not verify (" + why + ")");
  }
  return ImportOutcome::added;
}

std::string results_digest(const std::string& results_file, const std::string& id) {
  h5::QuietErrors quiet;
  h5::Handle src = h5::open_file_read(results_file);
  h5::Handle cases = h5::open_group(src, "cases");
  h5::Handle g = h5::open_group(cases, id);
  return digest_of(g, false);
}

namespace {

/// One case's attributes and datasets into the /case group of a part file.
void fill_part(hid_t file, const CaseResult& r) {
  h5::Handle g = h5::create_group(file, "case");
  h5::write_attr(g, "id", r.id);
  h5::write_attr(g, "index", static_cast<long long>(r.index));
  h5::write_attr(g, "status", r.status);
  h5::write_attr(g, "message", r.message);
  h5::write_attr(g, "parameters", r.parameters.dump());
  h5::write_attr(g, "summary", r.summary.dump());
  h5::write_attr(g, "units", r.units.dump());
  h5::write_attr(g, "solver_stats", r.solver_stats.dump());
  h5::write_attr(g, "wall_time", r.wall_time);
  h5::write_attr(g, "peak_memory", r.peak_memory);
  h5::write_attr(g, "model_version", std::string(kModelVersion));
  h5::write_attr(g, "toolkit_version", std::string(toolkit_version));
  if (r.status == "done") {
    write_columns(g, "curves", r.curves);
    write_columns(g, "err", r.err);
    write_columns(g, "solves", r.solves);
    if (!r.fields.empty()) write_columns(g, "fields", r.fields);
    if (!r.events.empty()) write_columns(g, "events", r.events);
  }
  h5::write_attr(g, "digest", part_digest(g));
  h5::write_attr(g, "complete", 1.0);  // last: a part without it is incomplete
}

}  // namespace

void ResultStore::write(const CaseResult& r) {
  std::lock_guard lock(mutex_);
  h5::QuietErrors quiet;  // a failure is raised with its reason; HDF5's stack dump would only add noise
  const std::string final_path = (fs::path(parts_dir()) / (r.id + ".h5")).string();
  write_file_atomically(final_path, final_path + ".tmp", [&](hid_t f) { fill_part(f, r); });
}

namespace {

/// Mean, standard deviation (n - 1), coefficient of variation, min and max of the finished cases' values,
/// NaNs left out.
json spread_of(const std::vector<double>& v) {
  std::vector<double> x;
  for (double d : v)
    if (std::isfinite(d)) x.push_back(d);
  json out = {{"n", x.size()}};
  if (x.empty()) return out;
  double mean = 0.0;
  for (double d : x) mean += d;
  mean /= static_cast<double>(x.size());
  double var = 0.0;
  for (double d : x) var += (d - mean) * (d - mean);
  const double sd = x.size() > 1 ? std::sqrt(var / static_cast<double>(x.size() - 1)) : 0.0;
  out["mean"] = mean;
  out["std"] = sd;
  out["cv"] = mean != 0.0 ? sd / std::abs(mean) : std::nan("");
  out["min"] = *std::min_element(x.begin(), x.end());
  out["max"] = *std::max_element(x.begin(), x.end());
  return out;
}

/// "Is toughness a property?": the spread of each toughness-like result over all finished cases and per
/// group (specimen, material, specimen type), stored as the /summary dataset's "spread" attribute.
template <class Row, class TextOf, class RealOf, class Col>
json spread_statistics(const std::vector<Row>& rows, TextOf&& text_of, RealOf&& real_of, const std::vector<Col>& cols) {
  json out = json::object();
  for (const char* name : {"G_init", "K_init", "G_peak", "G_energy", "G_compliance", "P_init", "peak_load"}) {
    const Col* col = nullptr;
    for (const auto& c : cols)
      if (c.name == name) col = &c;
    if (!col) continue;
    std::vector<double> all;
    std::map<std::string, std::map<std::string, std::vector<double>>> groups;
    for (const auto& r : rows) {
      if (r.part["status"] != "done") continue;
      const double v = real_of(r, *col);
      all.push_back(v);
      for (const char* g : {"specimen", "material", "specimen_type"}) groups[g][text_of(r, g)].push_back(v);
    }
    json entry = {{"all", spread_of(all)}};
    for (const auto& [g, members] : groups)
      for (const auto& [label, values] : members) entry["by_" + g][label] = spread_of(values);
    out[name] = entry;
  }
  return out;
}

/// The text of a label column of a row.
std::string text_of(const Row& r, const std::string& name) {
  const json& p = r.part["parameters"];
  if (name == "id") return r.part["id"];
  if (name == "status") return r.part["status"];
  if (name == "message") return r.part["message"];
  if (name == "material") return p.contains("material") ? p["material"].value("name", "") : "";
  if (name == "specimen") return p.contains("specimen") ? p["specimen"].value("name", "") : "";
  if (name == "specimen_type") return p.contains("specimen") ? p["specimen"].value("type", "") : "";
  return "";
}

/// The value of a numeric column of a row: a result, a swept parameter or the wall time; anything but a
/// number stored under a column (null for a non-finite value, text) is NaN there.
double real_of(const Row& r, const SummaryColumn& c, const std::vector<std::string>& swept) {
  const auto number = [](const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  if (c.name == "wall_time" || c.name == "peak_memory") return number(r.part[c.name]);
  if (r.part["summary"].is_object() && r.part["summary"].contains(c.name)) return number(r.part["summary"][c.name]);
  for (const auto& p : swept)
    if (column_of_pointer(p) == c.name) {
      const json::json_pointer jp(p);
      const json& params = r.part["parameters"];
      if (params.contains(jp) && params[jp].is_number()) return params[jp].get<double>();
    }
  return std::numeric_limits<double>::quiet_NaN();
}

/// The summary's columns: fixed labels, then results (preferred order first), then swept parameters,
/// then timing; text columns as wide as their longest entry, offsets packed.
std::vector<SummaryColumn> summary_columns(const std::vector<Row>& rows, const Manifest& m) {
  std::vector<SummaryColumn> cols{
      {"index", SummaryColumn::integer, "", 8}, {"id", SummaryColumn::text, "", 17},
      {"status", SummaryColumn::text, "", 7},   {"material", SummaryColumn::text, "", 1},
      {"specimen", SummaryColumn::text, "", 1}, {"specimen_type", SummaryColumn::text, "", 1}};
  std::set<std::string> result_keys;
  json units = json::object();
  for (const auto& r : rows)
    for (const auto& [k, v] : r.part["summary"].items()) {
      result_keys.insert(k);
      if (r.part["units"].contains(k)) units[k] = r.part["units"][k];
    }
  for (const auto& k : preferred_order())
    if (result_keys.erase(k)) cols.push_back({k, SummaryColumn::real, units.value(k, ""), 8});
  for (const auto& k : result_keys) cols.push_back({k, SummaryColumn::real, units.value(k, ""), 8});
  for (const auto& p : m.swept_parameters) cols.push_back({column_of_pointer(p), SummaryColumn::real, "", 8});
  cols.push_back({"wall_time", SummaryColumn::real, "s", 8});
  cols.push_back({"peak_memory", SummaryColumn::real, "B", 8});
  cols.push_back({"message", SummaryColumn::text, "", 1});

  std::size_t offset = 0;
  for (auto& c : cols) {
    if (c.type == SummaryColumn::text)
      for (const auto& r : rows) c.width = std::max(c.width, text_of(r, c.name).size() + 1);
    c.offset = offset;
    offset += c.width;
  }
  return cols;
}

/// The rows packed as the summary's compound records.
std::vector<char> pack_rows(const std::vector<Row>& rows, const std::vector<SummaryColumn>& cols, const Manifest& m,
                            std::size_t row_bytes) {
  std::vector<char> buffer(row_bytes * rows.size(), '\0');
  for (std::size_t i = 0; i < rows.size(); ++i) {
    char* base = buffer.data() + i * row_bytes;
    for (const auto& c : cols) {
      if (c.type == SummaryColumn::integer) {
        const long long v = static_cast<long long>(rows[i].index);
        std::memcpy(base + c.offset, &v, 8);
      } else if (c.type == SummaryColumn::real) {
        const double v = real_of(rows[i], c, m.swept_parameters);
        std::memcpy(base + c.offset, &v, 8);
      } else {
        const std::string s = text_of(rows[i], c.name);
        std::memcpy(base + c.offset, s.data(), std::min(s.size(), c.width - 1));
      }
    }
  }
  return buffer;
}

/// The /summary dataset: one compound record per case, with the columns' units and the spread statistics.
void write_summary(hid_t f, const std::vector<Row>& rows, const std::vector<SummaryColumn>& cols, const Manifest& m,
                   std::size_t row_bytes, const std::vector<char>& buffer) {
  h5::Handle mtype(h5::check(H5Tcreate(H5T_COMPOUND, row_bytes), "compound type"));
  std::vector<h5::Handle> string_types;
  for (const auto& c : cols) {
    hid_t t = H5T_NATIVE_DOUBLE;
    if (c.type == SummaryColumn::integer) t = H5T_NATIVE_LLONG;
    if (c.type == SummaryColumn::text) {
      string_types.emplace_back(H5Tcopy(H5T_C_S1));
      H5Tset_size(string_types.back(), c.width);
      H5Tset_strpad(string_types.back(), H5T_STR_NULLTERM);
      H5Tset_cset(string_types.back(), H5T_CSET_UTF8);
      t = string_types.back();
    }
    h5::check_status(H5Tinsert(mtype, c.name.c_str(), c.offset, t), "summary column " + c.name);
  }
  const hsize_t dims[1] = {rows.size()};
  h5::Handle space(h5::check(H5Screate_simple(1, dims, nullptr), "summary space"));
  h5::Handle dset(h5::check(H5Dcreate2(f, "summary", mtype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "summary"));
  if (!rows.empty())
    h5::check_status(H5Dwrite(dset, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), "summary rows");
  json col_units = json::object();
  for (const auto& c : cols) col_units[c.name] = c.unit;
  h5::write_attr(dset, "units", col_units.dump());
  h5::write_attr(
      dset, "spread",
      spread_statistics(
          rows, text_of, [&](const Row& r, const SummaryColumn& c) { return real_of(r, c, m.swept_parameters); }, cols)
          .dump());
}

/// /cases/<id>: each case copied whole from its part, with its index in this manifest.
void copy_cases(hid_t f, const std::vector<Row>& rows) {
  h5::Handle cases = h5::create_group(f, "cases");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string id = rows[i].part["id"];
    h5::Handle part = h5::open_file_read(rows[i].file);
    h5::check_status(H5Ocopy(part, "case", cases, id.c_str(), H5P_DEFAULT, H5P_DEFAULT), "copying case " + id);
    h5::Handle g = h5::open_group(cases, id);
    H5Adelete(g, "index");
    h5::write_attr(g, "index", static_cast<long long>(rows[i].index));
  }
}

/// The rows of `m`'s cases whose parts verify, in manifest order; a damaged part is warned about and
/// left out until its case runs again.
std::vector<Row> gather_rows(const std::string& parts_dir, const Manifest& m, AssemblyCounts& counts) {
  std::vector<Row> rows;
  for (const auto& c : m.cases) {
    const std::string p = (fs::path(parts_dir) / (c.id + ".h5")).string();
    std::string why;
    h5::Handle f = open_verified_part(p, why);
    if (!f.valid()) {
      std::error_code ec;
      if (fs::exists(p, ec)) warn_damaged(c.id, why, "left out until the case runs again");
      ++counts.missing;
      continue;
    }
    h5::Handle g = h5::open_group(f, "case");
    json a;
    for (const char* k : {"id", "status", "message"}) a[k] = h5::read_attr_string(g, k).value_or("");
    for (const char* k : {"parameters", "summary", "units"}) a[k] = stored_object(g, k);
    a["wall_time"] = h5::read_attr_double(g, "wall_time").value_or(std::nan(""));
    a["peak_memory"] = h5::read_attr_double(g, "peak_memory").value_or(std::nan(""));
    (a["status"] == "done" ? counts.done : counts.failed)++;
    rows.push_back({a, c.index, p});
  }

  return rows;
}

}  // namespace

AssemblyCounts ResultStore::assemble(const Manifest& m) {
  std::lock_guard lock(mutex_);
  h5::QuietErrors quiet;
  AssemblyCounts counts;
  const std::vector<Row> rows = gather_rows(parts_dir(), m, counts);
  const std::vector<SummaryColumn> cols = summary_columns(rows, m);
  const std::size_t row_bytes = cols.back().offset + cols.back().width;
  const std::vector<char> buffer = pack_rows(rows, cols, m, row_bytes);
  json swept_columns = json::array();
  for (const auto& p : m.swept_parameters) swept_columns.push_back(column_of_pointer(p));
  // HDF5 1.10 can crash in H5Ocopy when the destination cannot grow, so the room for the assembled
  // file (at most the parts it copies plus the summary table) is checked before it is written
  std::uintmax_t estimate = (1u << 20) + row_bytes * rows.size();
  for (const auto& r : rows) estimate += fs::file_size(r.file);
  check_room(path_, estimate);
  const std::string tmp = path_ + ".assembling." + std::to_string(::getpid());
  write_file_atomically(path_, tmp, [&](hid_t f) {
    h5::write_attr(f, "toolkit_version", std::string(toolkit_version));
    h5::write_attr(f, "model_version", std::string(kModelVersion));
    h5::write_attr(f, "git_sha", std::string(git_sha()));
    h5::write_attr(f, "created", now_iso8601());
    h5::write_attr(f, "campaign", m.name);
    h5::write_attr(f, "description", m.description);
    h5::write_attr(f, "manifest", m.canonical.dump());
    h5::write_attr(f, "manifest_hash", m.hash);
    h5::write_attr(f, "manifest_file", m.file);
    h5::write_attr(f, "swept_columns", swept_columns.dump());
    write_run_provenance(f);
    h5::write_attr(f, "n_cases", static_cast<long long>(m.cases.size()));
    h5::write_attr(f, "n_done", static_cast<long long>(counts.done));
    h5::write_attr(f, "n_failed", static_cast<long long>(counts.failed));

    write_summary(f, rows, cols, m, row_bytes, buffer);
    copy_cases(f, rows);
  });
  return counts;
}

// ------------------------------------------------------------------------------------------- reading

json read_provenance(const std::string& path) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path);
  json out;
  for (const char* k : {"toolkit_version", "model_version", "git_sha", "created", "campaign", "description",
                        "manifest_hash", "manifest_file", "swept_columns"})
    out[k] = h5::read_attr_string(f, k).value_or("");
  for (const char* k : {"n_cases", "n_done", "n_failed"}) {
    h5::QuietErrors q;
    long long v = 0;
    h5::Handle a(H5Aopen(f, k, H5P_DEFAULT));
    if (a.valid()) H5Aread(a, H5T_NATIVE_LLONG, &v);
    out[k] = v;
  }
  return out;
}

json read_summary(const std::string& path) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path);
  h5::Handle dset(h5::check(H5Dopen2(f, "summary", H5P_DEFAULT), path + ": /summary"));
  h5::Handle ftype(H5Dget_type(dset));
  h5::Handle space(H5Dget_space(dset));
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  json rows = json::array();
  for (std::size_t i = 0; i < n; ++i) rows.push_back(json::object());
  const int members = H5Tget_nmembers(ftype);
  for (int m = 0; m < members; ++m) {
    char* cname = H5Tget_member_name(ftype, static_cast<unsigned>(m));
    const std::string name(cname);
    H5free_memory(cname);
    h5::Handle mt(H5Tget_member_type(ftype, static_cast<unsigned>(m)));
    const H5T_class_t cls = H5Tget_class(mt);
    if (cls == H5T_STRING) {
      const std::size_t w = H5Tget_size(mt);
      h5::Handle st(H5Tcopy(H5T_C_S1));
      H5Tset_size(st, w);
      H5Tset_cset(st, H5Tget_cset(mt));
      H5Tset_strpad(st, H5Tget_strpad(mt));
      h5::Handle ct(H5Tcreate(H5T_COMPOUND, w));
      H5Tinsert(ct, name.c_str(), 0, st);
      std::vector<char> buf(w * n);
      if (n) h5::check_status(H5Dread(dset, ct, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "summary column " + name);
      for (std::size_t i = 0; i < n; ++i) {
        const char* s = buf.data() + i * w;
        rows[i][name] = std::string(s, strnlen(s, w));
      }
    } else {
      const bool integer = cls == H5T_INTEGER;
      h5::Handle ct(H5Tcreate(H5T_COMPOUND, 8));
      H5Tinsert(ct, name.c_str(), 0, integer ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE);
      std::vector<char> buf(8 * n);
      if (n) h5::check_status(H5Dread(dset, ct, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "summary column " + name);
      for (std::size_t i = 0; i < n; ++i) {
        if (integer) {
          long long v;
          std::memcpy(&v, buf.data() + 8 * i, 8);
          rows[i][name] = v;
        } else {
          double v;
          std::memcpy(&v, buf.data() + 8 * i, 8);
          rows[i][name] = std::isfinite(v) ? json(v) : json(nullptr);
        }
      }
    }
  }
  return rows;
}

json read_case(const std::string& path, const std::string& id) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path);
  if (!h5::exists(f, "cases") || !h5::exists(h5::open_group(f, "cases"), id))
    throw std::out_of_range(path + ": no case with id " + id);
  h5::Handle g = h5::open_group(h5::open_group(f, "cases"), id);
  json out;
  for (const char* k : {"id", "status", "message", "model_version"}) out[k] = h5::read_attr_string(g, k).value_or("");
  for (const char* k : {"parameters", "summary", "units", "solver_stats"})
    out[k] = json::parse(h5::read_attr_string(g, k).value_or("{}"));
  out["wall_time"] = h5::read_attr_double(g, "wall_time").value_or(0.0);
  out["peak_memory"] = h5::read_attr_double(g, "peak_memory").value_or(std::nan(""));
  for (const char* grp : {"curves", "err", "solves", "fields", "events"}) {
    if (!h5::exists(g, grp)) continue;
    out["datasets"][grp] = h5::member_names(h5::open_group(g, grp));
  }
  return out;
}

}  // namespace toughness::studies
