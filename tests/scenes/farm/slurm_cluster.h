// SPDX-License-Identifier: MIT
//
// A private Slurm cluster on this machine, for tests against the real Slurm (Debian 12:
// slurm-wlm 22.05, munge 0.5; slurmdbd + mariadb-server for accounting). It follows the recipe
// of shared/research/distributed.md: no systemd, every daemon started by hand as root, with
// everything (config, munge key and socket, state, spool, logs, pid files, database) in one
// temporary folder and nothing written to /etc or /run.
//
//   munged      own key and socket (AuthInfo=socket=...)
//   mariadbd    own data folder, unix socket only, no grant tables (accounting only)
//   slurmdbd    accounting_storage/mysql on that socket, so that `sacct` answers
//   slurmctld   ports chosen free at start, so two clusters (or a system Slurm) do not clash
//   slurmd x N  virtual nodes n1..nN on this host, each with its own port, spool and log
//
// The cluster stops exactly the daemons it started, by the pids in its pid files (each checked
// to belong to this folder before it is signalled), then removes the folder: on stop(), in
// the destructor, and — through a guard process that waits for this process to end — also
// when the test process crashes or is killed.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/farm/process.h"
#include "scenes/farm/slurm.h"

namespace xanim::scenes::farm::test {

struct SlurmClusterOptions {
  int nodes = 2;            // virtual nodes n1..nN
  int cpus_per_node = 1;    // CPUs each node offers (this machine has 2 cores)
  bool accounting = true;   // slurmdbd + mariadbd, so that sacct reports jobs
  long max_array_size = 0;  // slurm.conf's MaxArraySize; 0 = Slurm's default (1001)
};

class SlurmCluster {
 public:
  // Why a cluster cannot be started here (not root, a program missing), or nothing. Tests
  // skip with this reason; a start that fails for any other reason is a test failure.
  static std::optional<std::string> unavailable(const SlurmClusterOptions& options);

  // Starts the daemons and waits until every node is idle.
  static Expected<std::unique_ptr<SlurmCluster>> start(const SlurmClusterOptions& options);

  ~SlurmCluster();
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // Stops the daemons (slurmd, slurmctld, slurmdbd, mariadbd, munged, in that order) and
  // removes the folder. An Error names a daemon that had to be killed with SIGKILL or that
  // would not die.
  Expected<void> stop();

  const std::filesystem::path& dir() const { return dir_; }
  std::string conf() const { return (dir_ / "etc" / "slurm.conf").string(); }
  std::vector<std::string> node_names() const;
  std::string partition() const { return "farm"; }
  // The client programs with SLURM_CONF pointing here (absolute paths).
  SlurmTools tools() const;
  // Runs a Slurm client program (sbatch, squeue, ...; found like the daemons) with SLURM_CONF.
  Expected<ProcessResult> run(std::vector<std::string> argv, double timeout_s = 60) const;

  double startup_s() const { return startup_s_; }  // munged start .. every node idle
  double stop_s() const { return stop_s_; }        // the last stop()
  // The last lines of the daemons' logs, for failure messages.
  std::string log_tail(int lines = 15) const;

 private:
  SlurmCluster() = default;
  Expected<void> launch(const SlurmClusterOptions& options);

  std::filesystem::path dir_;
  SlurmClusterOptions options_;
  std::vector<std::pair<std::string, std::filesystem::path>> pid_files_;  // in stop order
  int mariadbd_pid_ = -1;  // our own child: reaped by us
  int guard_pid_ = -1;
  int guard_fd_ = -1;  // its stdin; closing it (or dying) makes it clean up
  double startup_s_ = 0, stop_s_ = 0;
  bool stopped_ = false;
};

// Polls `done` every `period_s` until it returns true or `timeout_s` passes; whether it did.
bool wait_until(const std::function<bool()>& done, double timeout_s, double period_s = 0.05);

}  // namespace xanim::scenes::farm::test
