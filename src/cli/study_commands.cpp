#include "cli/study_commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cli/option_parsing.h"
#include "core/error.h"
#include "report/report_table.h"
#include "report/study_report.h"
#include "sched/local_executor.h"
#include "sched/mpi_executor.h"
#include "sched/srun_executor.h"
#include "sched/stop_signal.h"
#include "sched/study_database.h"
#include "sched/study_lock.h"
#include "sched/usable_cores.h"
#include "sched/worker_command.h"
#include "store/results_database.h"
#include "study/json_document.h"
#include "study/makespan.h"
#include "study/rate_estimate.h"
#include "study/study_spec.h"

namespace cli {

namespace {

using nlohmann::json;

struct StudyOptions {
  std::string target;  // a study file, or empty with --db
  std::string db;
  bool json_output = false;
  bool csv_output = false;
  int jobs = 0;
  int retries = 1;
  double checkpoint_every = 5.0;
  int threads_per_job = 0;
  std::string
      launcher;   // run --launcher; empty: mpi under mpirun/srun with several ranks, else local
  int cores = 0;  // plan --cores
  int nodes = 1;
  std::string sql;
  std::string out;
  std::string format;
  bool list_job_folders = false;        // status --jobs
  std::vector<std::string> query_args;  // query [STUDY.json] SQL
  std::string job;                      // worker --job
  int threads = 1;                      // worker --threads
  int protocol_fd = 1;                  // worker --protocol-fd
  int grant_fd = -1;                    // worker --grant-fd
};

// The database of a study file, or the one given.
std::string existing_database(const StudyOptions& o) {
  std::string path = o.db;
  if (path.empty()) {
    if (o.target.empty()) throw drumix::Error("usage", "give a study file or --db FILE");
    path = "results/" + study::load_study(o.target).name + "/study.sqlite";
  }
  if (!std::filesystem::exists(path)) {
    throw drumix::Error(path, "no results database here (run the study first)");
  }
  return path;
}

void run_validate(const StudyOptions& o) {
  // A job or scene file is checked by simulate, not by the study loader, whose schema would
  // only say that "kind" is not "study".
  const study::JsonDocument document = study::read_json_file(o.target);
  if (document.root.is_object() && document.root.contains("kind") &&
      document.root["kind"] != "study") {
    throw drumix::Error(
        o.target + ": /kind",
        fmt::format("this is a {} job file, not a study: `drumix validate` checks studies; "
                    "check a job with `drumix simulate --dry-run {}`",
                    document.root["kind"].is_string() ? document.root["kind"].get<std::string>()
                                                      : document.root["kind"].dump(),
                    o.target));
  }
  const study::Study s = study::load_study(o.target);
  for (const auto& warning : s.warnings) std::cerr << "drumix: warning: " << warning << "\n";
  std::cout << fmt::format("{}: valid study '{}', {} distinct jobs\n", o.target, s.name,
                           s.jobs.size());
}

// The measured rates of the finished jobs in the study's database and in every results database
// beside it (results/*/study.sqlite): what this machine has shown it runs at. A database that
// cannot be read is passed over.
std::vector<study::RecordedRate> recorded_rates(const std::string& study_database) {
  std::set<std::string> paths;
  if (std::filesystem::exists(study_database)) paths.insert(study_database);
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("results", error)) {
    const auto file = entry.path() / "study.sqlite";
    if (std::filesystem::is_regular_file(file, error)) paths.insert(file.string());
  }
  std::vector<study::RecordedRate> rates;
  for (const auto& path : paths) {
    try {
      store::ResultsDatabase database(path, store::ResultsDatabase::Mode::kReadOnly);
      for (const auto& st : database.studies()) {
        for (const auto& j : database.jobs(st.name)) {
          if (j.state != store::JobState::kDone || !j.particles || !j.steps || !j.wall_seconds ||
              *j.wall_seconds <= 0.0) {
            continue;
          }
          const json spec = json::parse(j.spec_json, nullptr, false);
          if (!spec.is_object() || !spec.contains("drum")) continue;
          const json& drum = spec["drum"];
          rates.push_back({study::drum_kind(drum.value("diameter", 0.0),
                                            drum.value("paddles", json::array()).size(),
                                            spec["bed"].value("dispersity", "mono") == "bi"),
                           static_cast<double>(*j.particles),
                           static_cast<double>(*j.particles) * static_cast<double>(*j.steps) /
                               *j.wall_seconds});
        }
      }
    } catch (const drumix::Error&) {
      // Another drumix's database, or a damaged one: its rates are not used.
    }
  }
  return rates;
}

// A study's cost from recorded rates where there are any, else the benchmark figure: in
// core-hours with a range, and in wall time on this machine under its present load.
struct CostEstimate {
  std::vector<double> core_hours;  // per job, from the median rate or the benchmark figure
  std::vector<std::string> source;
  double total = 0.0;
  double low = 0.0;
  double high = 0.0;
  std::size_t from_records = 0;
};

CostEstimate estimate_cost(const study::Study& s, const std::vector<study::RecordedRate>& rates,
                           const std::function<bool(const std::string&)>& skip) {
  CostEstimate c;
  for (const auto& j : s.jobs) {
    const double beads = static_cast<double>(j.job.bed.counts[0] + j.job.bed.counts[1]);
    const double work = beads * static_cast<double>(j.job.total_steps()) / 3600.0;
    const auto like =
        study::similar_rate(rates,
                            study::drum_kind(j.job.drum.diameter, j.job.drum.paddles.size(),
                                             j.job.bed.dispersity == study::Dispersity::kBi),
                            beads);
    const double hours = like ? work / like->median : j.estimated_core_hours;
    c.core_hours.push_back(hours);
    c.source.push_back(like ? fmt::format("{} job{}", like->jobs, like->jobs == 1 ? "" : "s")
                            : "bench");
    if (skip(j.id())) continue;
    c.total += hours;
    c.low += like ? work / like->high : hours;
    c.high += like ? work / like->low : hours;
    c.from_records += like ? 1 : 0;
  }
  return c;
}

// "21.3 core-hours (18.0-25.1), 4 of 18 jobs from the recorded rates of similar jobs, 14 from
// the benchmark figure; wall time here now: 12.1 h (10.2-14.3) on 2 cores at load 0.3".
std::string describe_cost(const CostEstimate& c, std::size_t jobs) {
  const int cores = sched::usable_cores();
  double load = 0.0;
  std::ifstream("/proc/loadavg") >> load;
  const double free_cores = std::max(1.0, cores - load);
  const auto range = [](double low, double high) {
    const std::string from = fmt::format("{:.2f}", low);
    const std::string to = fmt::format("{:.2f}", high);
    return from == to ? std::string() : fmt::format(" ({}-{})", from, to);
  };
  return fmt::format(
      "{:.2f} core-hours{}: {} of {} jobs estimated from the recorded rates of similar jobs "
      "(the same drum and beds, beads within a factor 1.5), {} from the benchmark figure "
      "{:.3g} particle-steps/s a core; wall time on this machine now, {} cores at load {:.2f}: "
      "about {:.2f} h{}",
      c.total, range(c.low, c.high), c.from_records, jobs, jobs - c.from_records,
      study::kEstimatedParticleStepsPerSecond, cores, load, c.total / free_cores,
      range(c.low / free_cores, c.high / free_cores));
}

void run_plan(const StudyOptions& o) {
  const study::Study s = study::load_study(o.target);
  for (const auto& warning : s.warnings) std::cerr << "drumix: warning: " << warning << "\n";
  std::map<std::string, store::JobRecord> known;
  const std::string db = o.db.empty() ? s.results_folder() + "/study.sqlite" : o.db;
  if (std::filesystem::exists(db)) {
    store::ResultsDatabase database(db, store::ResultsDatabase::Mode::kReadOnly);
    for (auto& r : database.jobs(s.name)) known[r.id] = r;
  }
  const CostEstimate cost =
      estimate_cost(s, recorded_rates(db), [](const std::string&) { return false; });
  double total_hours = 0.0;
  json jobs = json::array();
  for (std::size_t k = 0; k < s.jobs.size(); ++k) {
    const auto& j = s.jobs[k];
    const std::string state =
        known.count(j.id()) ? std::string(store::to_string(known[j.id()].state)) : "new";
    json factors = json::object();
    for (const auto& [path, value] : j.expanded.factors) factors[path] = value;
    jobs.push_back({{"id", j.id()},
                    {"label", j.expanded.label},
                    {"factors", factors},
                    {"particles", j.job.bed.counts[0] + j.job.bed.counts[1]},
                    {"time_step", j.job.time_step},
                    {"steps", j.job.total_steps()},
                    {"estimated_core_hours", cost.core_hours[k]},
                    {"estimated_from", cost.source[k]},
                    {"state", state}});
    total_hours += cost.core_hours[k];
  }
  if (o.json_output) {
    std::cout << json{{"study", s.name},
                      {"jobs", jobs},
                      {"total_core_hours", total_hours},
                      {"total_core_hours_low", cost.low},
                      {"total_core_hours_high", cost.high},
                      {"jobs_from_recorded_rates", cost.from_records}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << fmt::format("{:<16} {:<24} {:>8} {:>10} {:>9} {:>10} {:<8} {:<12} {}\n", "id",
                           "case", "beads", "dt [s]", "steps", "core-h", "from", "state",
                           "factors");
  for (const auto& j : jobs) {
    std::string factors;
    for (const auto& [k, v] : j["factors"].items()) {
      factors += (factors.empty() ? "" : ", ") + k + "=" +
                 (v.is_string() ? v.get<std::string>() : v.dump());
    }
    std::cout << fmt::format(
        "{:<16} {:<24} {:>8} {:>10.4g} {:>9} {:>10.3f} {:<8} {:<12} {}\n",
        j["id"].get<std::string>(), j["label"].get<std::string>(),
        j["particles"].get<std::size_t>(), j["time_step"].get<double>(),
        j["steps"].get<std::uint64_t>(), j["estimated_core_hours"].get<double>(),
        j["estimated_from"].get<std::string>(), j["state"].get<std::string>(), factors);
  }
  std::cout << fmt::format("{} jobs, {}\n", jobs.size(), describe_cost(cost, jobs.size()));
  if (o.cores > 0) {
    const std::vector<double>& costs = cost.core_hours;
    const study::ThreadModel model{study::kMeasuredTwoThreadEfficiency};
    const study::Makespan m = study::projected_makespan(costs, o.cores, o.nodes, model);
    std::cout << fmt::format(
        "projected makespan on {} node(s) of {} cores: {:.2f} h (the largest job on up to {} {}; "
        "{:.3g} particle-steps/s a core, thread efficiency {:.2f} on 2 threads, measured, and "
        "1/(1 + {:.3f} (T - 1)) beyond)\n",
        o.nodes, o.cores, m.hours, m.largest_job_threads,
        m.largest_job_threads == 1 ? "thread" : "threads", study::kEstimatedParticleStepsPerSecond,
        model.two_thread_efficiency, 1.0 / model.two_thread_efficiency - 1.0);
  }
}

void run_run(const StudyOptions& o) {
  sched::install_stop_handlers();  // first: a SIGTERM while the study loads still stops cleanly
  const study::Study s = study::load_study(o.target);
  sched::RunOptions options;
  options.database = o.db;
  options.jobs = o.jobs;
  options.retries = o.retries;
  options.checkpoint_every = o.checkpoint_every;
  options.threads_per_job = o.threads_per_job;
  const std::string launcher = !o.launcher.empty()                    ? o.launcher
                               : sched::launched_with_several_ranks() ? "mpi"
                                                                      : "local";
  command_exit_code() = launcher == "mpi"    ? sched::run_study_mpi(s, options)
                        : launcher == "srun" ? sched::run_study_srun(s, options)
                                             : sched::run_study(s, options);
}

// status --jobs: each job's label, state and folder (beside the database, as `drumix run` lays
// them out: results/<study>/jobs/<id>/, each with a job.json that describes it).
void print_job_folders(const store::ResultsDatabase& database, const std::string& path) {
  const std::filesystem::path jobs = std::filesystem::path(path).parent_path() / "jobs";
  for (const auto& st : database.studies()) {
    std::cout << fmt::format("study {}: label -> folder\n", st.name);
    for (const auto& j : database.jobs(st.name)) {
      const auto folder = jobs / j.id;
      std::cout << fmt::format("  {:<40} {:<11} {}{}\n", j.label, store::to_string(j.state),
                               folder.string(),
                               std::filesystem::exists(folder) ? "" : "  (no folder yet)");
    }
  }
}

// With a study file: whether it still says what the database recorded when it last ran. The
// database holds that run's design, and status and report show it; a file edited since (a level
// removed, a case added) is said, with how its jobs differ, so that nobody reads the old design
// as the new one.
void warn_if_edited(const StudyOptions& o, const store::ResultsDatabase& database) {
  if (o.target.empty()) return;
  const study::Study study = study::load_study(o.target);
  std::optional<store::StudyRecord> recorded;
  for (const auto& st : database.studies()) {
    if (st.name == study.name) recorded = st;
  }
  if (!recorded || recorded->spec_json == study.text) return;
  std::set<std::string> in_file;
  for (const auto& job : study.jobs) in_file.insert(job.id());
  std::set<std::string> in_database;
  for (const auto& job : database.jobs(study.name)) in_database.insert(job.id);
  std::size_t only_file = 0;
  for (const auto& id : in_file) only_file += in_database.count(id) == 0;
  std::size_t only_database = 0;
  for (const auto& id : in_database) only_database += in_file.count(id) == 0;
  const std::string how =
      only_file == 0 && only_database == 0
          ? fmt::format(
                "its {} jobs are the same, but its labels, blocks, report settings or "
                "findings may differ",
                in_file.size())
          : fmt::format(
                "{} of its {} jobs are not in the database, and {} of the database's {} "
                "are no longer in the file",
                only_file, in_file.size(), only_database, in_database.size());
  std::cerr << fmt::format(
      "drumix: warning: {} has changed since the database recorded it (last run {}): {}; this "
      "shows the design the database recorded, until `drumix run {}` records the file's\n",
      o.target, recorded->updated_at, how, o.target);
}

// With the study file: what the jobs not yet done will take, as plan estimates it.
void print_remaining_cost(const StudyOptions& o, const store::ResultsDatabase& database,
                          const std::string& path) {
  if (o.target.empty()) return;
  const study::Study s = study::load_study(o.target);
  std::set<std::string> done;
  for (const auto& j : database.jobs(s.name)) {
    if (j.state == store::JobState::kDone) done.insert(j.id);
  }
  const CostEstimate cost = estimate_cost(
      s, recorded_rates(path), [&](const std::string& id) { return done.count(id) != 0; });
  const std::size_t left = s.jobs.size() - std::min(s.jobs.size(), done.size());
  if (left == 0) {
    std::cout << "left: no job, the study is done\n";
    return;
  }
  std::cout << fmt::format("left: {} jobs, {}\n", left, describe_cost(cost, left));
}

void run_status(const StudyOptions& o) {
  const std::string path = existing_database(o);
  store::ResultsDatabase database(path, store::ResultsDatabase::Mode::kReadOnly);
  warn_if_edited(o, database);
  if (o.list_job_folders) {
    print_job_folders(database, path);
    return;
  }
  for (const auto& st : database.studies()) {
    std::map<std::string, int> counts;
    const auto jobs = database.jobs(st.name);
    for (const auto& j : jobs) ++counts[std::string(store::to_string(j.state))];
    std::string summary;
    for (const auto& [state, n] : counts)
      summary += fmt::format("{}{} {}", summary.empty() ? "" : ", ", n, state);
    int incomplete = 0;
    for (const auto& j : jobs) incomplete += j.incomplete_series();
    if (incomplete > 0) {
      summary +=
          fmt::format(" ({} done with an incomplete series: `drumix run` reruns them)", incomplete);
    }
    std::cout << fmt::format("study {}: {} jobs: {}\n", st.name, jobs.size(), summary);
    // Per design block: its cases, their replicates, and how many of its runs are done.
    std::map<std::string, store::JobState> state_of;
    for (const auto& j : jobs) state_of[j.id] = j.state;
    for (const auto& block : database.blocks(st.name)) {
      std::set<std::string> cases;
      std::size_t replicates = 0;
      std::size_t done = 0;
      for (const auto& c : block.jobs) {
        cases.insert(c.case_label);
        replicates = std::max(replicates, c.replicate + 1);
        done += state_of.count(c.job) && state_of[c.job] == store::JobState::kDone;
      }
      std::cout << fmt::format("  block \"{}\": {} cases x {} replicate{}, {} of {} runs done\n",
                               block.label, cases.size(), replicates, replicates == 1 ? "" : "s",
                               done, block.jobs.size());
    }
    for (const auto& j : jobs) {
      const std::string flag =
          j.incomplete_series() ? "  INCOMPLETE: " + j.series_shortfall() : std::string();
      std::cout << fmt::format("  {:<16} {:<24} {:<11} attempts {}  {:5.1f} %{}{}\n", j.id, j.label,
                               store::to_string(j.state), j.attempts, 100.0 * j.progress, flag,
                               j.error.empty() ? "" : "  error: " + j.error);
    }
  }
  print_remaining_cost(o, database, path);
}

// Brings a results database to this drumix's schema without running anything (drumix run does
// the same before its first write). The database's lock keeps a running coordinator's database,
// which an older drumix may be writing, out of reach.
void run_upgrade(const StudyOptions& o) {
  const std::string path = existing_database(o);
  const sched::StudyLock lock(path, "the results database " + path,
                              sched::StudyLock::Holder::kNotWritten);
  const store::ResultsDatabase database(path, store::ResultsDatabase::Mode::kReadWrite);
  const int before = database.schema_version_at_open();
  const int after = database.schema_version();
  std::cout << (before == after ? fmt::format("{}: already at schema version {}\n", path, after)
                                : fmt::format("{}: schema version {} -> {} (docs/formats.md)\n",
                                              path, before, after));
}

void run_query(const StudyOptions& o) {
  store::ResultsDatabase database(existing_database(o), store::ResultsDatabase::Mode::kReadOnly);
  const store::QueryResult result = database.query(o.sql);
  if (o.json_output) {
    json rows = json::array();
    for (const auto& row : result.rows) {
      json r = json::object();
      for (std::size_t c = 0; c < row.size(); ++c) {
        const auto& cell = row[c];
        using T = store::QueryCell::Type;
        r[result.columns[c]] = cell.type == T::kNull      ? json(nullptr)
                               : cell.type == T::kInteger ? json(std::stoll(cell.text))
                               : cell.type == T::kReal    ? json(std::stod(cell.text))
                                                          : json(cell.text);
      }
      rows.push_back(r);
    }
    std::cout << rows.dump(2) << "\n";
    return;
  }
  if (o.csv_output) {
    const auto csv = report::csv_field;
    for (std::size_t c = 0; c < result.columns.size(); ++c) {
      std::cout << (c ? "," : "") << csv(result.columns[c]);
    }
    std::cout << "\n";
    for (const auto& row : result.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) std::cout << (c ? "," : "") << csv(row[c].text);
      std::cout << "\n";
    }
    return;
  }
  std::vector<std::size_t> width(result.columns.size());
  for (std::size_t c = 0; c < width.size(); ++c) width[c] = result.columns[c].size();
  for (const auto& row : result.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      width[c] = std::max(width[c], row[c].is_null() ? 4 : row[c].text.size());
    }
  }
  for (std::size_t c = 0; c < width.size(); ++c) {
    std::cout << fmt::format("{:<{}}{}", result.columns[c], width[c],
                             c + 1 < width.size() ? "  " : "\n");
  }
  for (const auto& row : result.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      std::cout << fmt::format("{:<{}}{}", row[c].is_null() ? "NULL" : row[c].text, width[c],
                               c + 1 < row.size() ? "  " : "\n");
    }
  }
}

void run_report(const StudyOptions& o) {
  const std::string db = existing_database(o);
  store::ResultsDatabase database(db, store::ResultsDatabase::Mode::kReadOnly);
  warn_if_edited(o, database);
  const auto files = report::write_study_report(database, o.out, o.format);
  for (const auto& f : files) std::cout << "wrote " << f << "\n";
}

}  // namespace

int& command_exit_code() {
  static int code = 0;
  return code;
}

void add_study_commands(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* validate =
      app.add_subcommand("validate", "Check a study file (schema and meaning); run nothing");
  validate->add_option("STUDY", o->target, "Study file (JSON)")->required();
  validate->callback([o] { run_validate(*o); });

  CLI::App* plan = app.add_subcommand(
      "plan",
      "List the jobs of a study: ids, cases, factors, beads, steps, estimated core-hours, state");
  plan->add_option("STUDY", o->target, "Study file (JSON)")->required();
  plan->add_option("--db", o->db, "Results database (default results/<study>/study.sqlite)");
  plan->add_flag("--json", o->json_output, "Print JSON");
  plan->add_option("--cores", o->cores,
                   "Also print the projected makespan on nodes of this many cores")
      ->check(CLI::PositiveNumber);
  plan->add_option("--nodes", o->nodes, "Nodes for --cores (default 1)")
      ->check(CLI::PositiveNumber);
  plan->callback([o] { run_plan(*o); });

  CLI::App* run = app.add_subcommand(
      "run", "Run the jobs of a study that are not done; resumes an interrupted study");
  run->add_option("STUDY", o->target, "Study file (JSON)")->required();
  run->add_option("--db", o->db, "Results database (default results/<study>/study.sqlite)");
  run->add_option("--jobs,-j", o->jobs,
                  "Jobs at a time (default: one per core this process may run on)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--retries", o->retries, "Extra attempts of a failed job (default 1)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--checkpoint-every", o->checkpoint_every,
                  "Simulated seconds between a job's checkpoints (default 5; 0: none)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--threads-per-job", o->threads_per_job,
                  "Engine threads of each job, fixed (default: the cores are shared out, one "
                  "each while jobs wait, then among the running jobs as others end; under "
                  "mpirun per node). Results do not depend on it")
      ->check(thread_count());
  run->add_option("--launcher", o->launcher,
                  "What runs the jobs: local (worker processes on this machine), mpi (the ranks "
                  "of mpirun: rank 0 coordinates), srun (each job a step of the Slurm allocation "
                  "this runs in; docs/cluster.md). Default: mpi when started with several ranks, "
                  "else local")
      ->check(CLI::IsMember({"local", "mpi", "srun"}));
  run->callback([o] { run_run(*o); });

  CLI::App* worker = app.add_subcommand(
      "worker",
      "Run one job of a study and stream its results as protocol lines (what `drumix run` "
      "starts for each job; docs/commands.md)");
  worker->add_option("STUDY", o->target, "Study file (JSON)")->required();
  worker->add_option("--job", o->job, "The job's id (drumix plan lists them)")->required();
  worker->add_option("--threads", o->threads, "Engine threads to start on (default 1)")
      ->check(thread_count());
  worker
      ->add_option("--checkpoint-every", o->checkpoint_every,
                   "Simulated seconds between checkpoints (default 5; 0: none)")
      ->check(CLI::NonNegativeNumber);
  worker
      ->add_option("--protocol-fd", o->protocol_fd,
                   "Descriptor the protocol lines go to (default 1, standard output)")
      ->check(CLI::NonNegativeNumber);
  worker->add_option("--grant-fd", o->grant_fd,
                     "Descriptor the coordinator's thread grants come on (default: none)");
  worker->callback([o] {
    sched::run_worker_command(o->target, o->job, o->threads, o->checkpoint_every, o->protocol_fd,
                              o->grant_fd);
  });

  CLI::App* status = app.add_subcommand(
      "status", "Jobs of the study by state, with attempts, errors and progress");
  status->add_option("STUDY", o->target, "Study file (JSON), to find its database");
  status->add_option("--db", o->db, "Results database");
  status->add_flag("--jobs", o->list_job_folders,
                   "List each job's label, state and folder (results/<study>/jobs/<id>/, with "
                   "its job.json)");
  status->callback([o] { run_status(*o); });

  CLI::App* query = app.add_subcommand("query", "Run read-only SQL against the results database");
  // [STUDY.json] SQL: the study file finds its database, as for status and report.
  query
      ->add_option("ARGS", o->query_args,
                   "[STUDY.json] SQL: one SQL statement (tables and views: SELECT * FROM about), "
                   "after the study file whose database it reads unless --db names one")
      ->required()
      ->expected(1, 2);
  query->add_option("--db", o->db, "Results database");
  query->add_flag("--csv", o->csv_output, "Print CSV");
  query->add_flag("--json", o->json_output, "Print JSON");
  query->callback([o] {
    o->sql = o->query_args.back();
    if (o->query_args.size() == 2) o->target = o->query_args.front();
    run_query(*o);
  });

  CLI::App* upgrade = app.add_subcommand(
      "upgrade",
      "Bring a results database written by an older drumix to this one's schema; run nothing");
  upgrade->add_option("STUDY", o->target, "Study file (JSON), to find its database");
  upgrade->add_option("--db", o->db, "Results database");
  upgrade->callback([o] { run_upgrade(*o); });

  CLI::App* report = app.add_subcommand("report", "Write the study's sensitivity tables and plots");
  report->add_option("STUDY", o->target, "Study file (JSON), to find its database");
  report->add_option("--db", o->db, "Results database");
  report->add_option("--out", o->out, "Output folder (default results/<study>/report)");
  report->add_option("--format", o->format, "md, csv or json (default: all three)")
      ->check(CLI::IsMember({"md", "csv", "json"}));
  report->callback([o] { run_report(*o); });
}

}  // namespace cli
