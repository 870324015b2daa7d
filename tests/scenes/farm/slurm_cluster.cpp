// SPDX-License-Identifier: MIT
#include "slurm_cluster.h"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scenes/farm/shell.h"

extern char** environ;

namespace xanim::scenes::farm::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kSlurmPrograms = {"munged",     "mungekey", "slurmctld", "slurmd",
                                                 "slurmstepd", "sbatch",   "squeue",    "sinfo",
                                                 "scontrol",   "scancel",  "sacct"};
const std::vector<std::string> kAccountingPrograms = {"slurmdbd", "mariadbd", "sacctmgr"};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// In PATH, or in the sbin folders a non-login root shell may lack.
std::optional<fs::path> find_program(const std::string& name) {
  std::vector<std::string> dirs;
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    for (std::string d; std::getline(s, d, ':');) dirs.push_back(d);
  }
  for (const char* d : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"}) dirs.push_back(d);
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / name;
    if (!d.empty() && ::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

std::string program(const std::string& name) {
  const auto p = find_program(name);
  return p ? p->string() : name;
}

// A TCP port nothing listens on now (any address: slurmd binds them all).
Expected<int> free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return unexpected(std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = 0;
  socklen_t size = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size) != 0) {
    ::close(fd);
    return unexpected(std::string("cannot find a free port: ") + std::strerror(errno));
  }
  ::close(fd);
  return static_cast<int>(ntohs(a.sin_port));
}

bool port_accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// 'R', 'S', ... from /proc/PID/stat; 0 when the process is gone.
char process_state(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t paren = stat.rfind(')');
  if (paren == std::string::npos || paren + 2 >= stat.size()) return 0;
  return stat[paren + 2];
}

// Gone, or a zombie waiting for PID 1 (which reaps slowly here): either way it is not running.
bool finished(pid_t pid) {
  const char state = process_state(pid);
  return state == 0 || state == 'Z' || state == 'X';
}

// Whether `pid` is a daemon of the cluster in `dir`: its command line or environment names the
// folder (slurmdbd takes its configuration only from SLURM_CONF). Protects against pid reuse.
bool belongs_to(pid_t pid, const fs::path& dir) {
  const std::string base = "/proc/" + std::to_string(pid);
  for (const char* file : {"/cmdline", "/environ"}) {
    if (read_text(base + file).find(dir.string()) != std::string::npos) return true;
  }
  return false;
}

std::optional<pid_t> read_pid(const fs::path& file) {
  std::string text = read_text(file);
  char* end = nullptr;
  const long pid = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || pid <= 1) return std::nullopt;
  return static_cast<pid_t>(pid);
}

// Starts argv in the background in its own session, output to `log`.
Expected<pid_t> spawn_background(const std::vector<std::string>& argv, const fs::path& log,
                                 const std::vector<std::string>& extra_env, int stdin_fd = -1) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_fd >= 0) {
    posix_spawn_file_actions_adddup2(&actions, stdin_fd, 0);
  } else {
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  }
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSID);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('=') + 1);
    bool replaced = false;
    for (const std::string& x : extra_env) replaced = replaced || x.rfind(name, 0) == 0;
    if (!replaced) env_strings.push_back(entry);
  }
  env_strings.insert(env_strings.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> env;
  for (std::string& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = -1;
  const int r =
      ::posix_spawn(&pid, argv[0].c_str(), &actions, &attributes, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (r != 0) return unexpected(argv[0] + ": cannot start: " + std::strerror(r));
  return pid;
}

std::string tail(const fs::path& file, int lines) {
  const std::string text = read_text(file);
  std::size_t at = text.size();
  for (int n = 0; n <= lines && at != std::string::npos && at > 0; ++n) {
    at = text.rfind('\n', at - 1);
  }
  return at == std::string::npos ? text : text.substr(at + 1);
}

}  // namespace

bool wait_until(const std::function<bool()>& done, double timeout_s, double period_s) {
  const auto t0 = Clock::now();
  for (;;) {
    if (done()) return true;
    if (seconds_since(t0) > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::duration<double>(period_s));
  }
}

std::optional<std::string> SlurmCluster::unavailable(const SlurmClusterOptions& options) {
  if (::geteuid() != 0) {
    return "needs root: munged, slurmctld and slurmd run as root in this test (no systemd)";
  }
  std::vector<std::string> missing;
  std::vector<std::string> needed = kSlurmPrograms;
  if (options.accounting)
    needed.insert(needed.end(), kAccountingPrograms.begin(), kAccountingPrograms.end());
  for (const std::string& p : needed) {
    if (!find_program(p)) missing.push_back(p);
  }
  if (missing.empty()) return std::nullopt;
  std::string list;
  for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
  return "Slurm is not installed here (missing " + list +
         "): apt-get install slurm-wlm slurm-client munge slurmdbd mariadb-server "
         "(scripts/bootstrap.sh test does)";
}

Expected<std::unique_ptr<SlurmCluster>> SlurmCluster::start(const SlurmClusterOptions& options) {
  if (auto reason = unavailable(options)) return unexpected(*reason);
  std::unique_ptr<SlurmCluster> cluster(new SlurmCluster());
  cluster->options_ = options;
  if (auto launched = cluster->launch(options); !launched) {
    const std::string logs = cluster->log_tail();
    (void)cluster->stop();
    return unexpected(launched.error().message + "\n" + logs);
  }
  return cluster;
}

Expected<void> SlurmCluster::launch(const SlurmClusterOptions& o) {
  std::string pattern = "/tmp/xanim-slurm-XXXXXX";
  if (!::mkdtemp(pattern.data()))
    return unexpected(std::string("mkdtemp: ") + std::strerror(errno));
  dir_ = pattern;
  // munged refuses a socket folder that others cannot traverse.
  fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
  for (const char* sub : {"etc", "state", "spool", "log", "run", "munge", "db"}) {
    fs::create_directories(dir_ / sub);
  }
  fs::permissions(dir_ / "munge", fs::perms::owner_all | fs::perms::group_read |
                                      fs::perms::group_exec | fs::perms::others_read |
                                      fs::perms::others_exec);

  // The guard: blocks on a pipe only we hold; when this process ends, however it ends, the
  // read returns and it stops whatever of this cluster is still running.
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return unexpected("pipe2 failed");
  const std::string d = shell_quote(dir_.string());
  const std::string guard =
      // The shell's own read: returns only at end of file, whatever is (not) in PATH.
      "while read -r line; do :; done\n"
      "D=" +
      d +
      "\n"
      "for sig in TERM KILL; do\n"
      "  for f in \"$D\"/run/slurmd-*.pid \"$D\"/run/slurmctld.pid \"$D\"/run/slurmdbd.pid "
      "\"$D\"/db/mysqld.pid \"$D\"/munge/munged.pid; do\n"
      "    [ -f \"$f\" ] || continue\n"
      "    p=$(cat \"$f\")\n"
      "    if cat /proc/$p/cmdline /proc/$p/environ 2>/dev/null | tr '\\0' '\\n' | grep -qF "
      "\"$D\"; "
      "then kill -$sig $p 2>/dev/null; fi\n"
      "  done\n"
      "  [ $sig = TERM ] && sleep 3\n"
      "done\n"
      "rm -rf \"$D\"\n";
  // Its own PATH: it must work whatever the test's environment is.
  auto guard_pid = spawn_background({"/bin/sh", "-c", guard}, "/dev/null",
                                    {"PATH=/usr/sbin:/usr/bin:/sbin:/bin"}, fds[0]);
  ::close(fds[0]);
  if (!guard_pid) {
    ::close(fds[1]);
    return unexpected(guard_pid.error());
  }
  guard_pid_ = *guard_pid;
  guard_fd_ = fds[1];

  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  std::string hostname = host;
  hostname = hostname.substr(0, hostname.find('.'));

  auto ctld_port = free_port();
  auto dbd_port = free_port();
  if (!ctld_port || !dbd_port) return unexpected("no free port");
  std::vector<int> node_ports;
  for (int n = 0; n < o.nodes; ++n) {
    auto port = free_port();
    if (!port) return unexpected(port.error());
    node_ports.push_back(*port);
  }

  const fs::path munge = dir_ / "munge";
  const std::string socket = (munge / "munge.socket.2").string();
  const auto t0 = Clock::now();
  ProcessOptions quick;
  quick.timeout_s = 30;

  auto key = run_process(
      {program("mungekey"), "--create", "--keyfile=" + (munge / "munge.key").string()}, quick);
  if (!key || !key->succeeded()) {
    return unexpected("mungekey failed: " + (key ? describe_failure(*key) : key.error().message));
  }
  fs::permissions(munge / "munge.key", fs::perms::owner_read);
  pid_files_.push_back({"munged", munge / "munged.pid"});
  auto munged = run_process({program("munged"), "--key-file=" + (munge / "munge.key").string(),
                             "--socket=" + socket, "--pid-file=" + (munge / "munged.pid").string(),
                             "--log-file=" + (munge / "munged.log").string(),
                             "--seed-file=" + (munge / "munged.seed").string()},
                            quick);
  if (!munged || !munged->succeeded()) {
    return unexpected("munged failed: " +
                      (munged ? describe_failure(*munged) : munged.error().message));
  }
  if (!wait_until([&] { return fs::exists(socket); }, 10)) return unexpected("munged: no socket");

  std::string conf;
  conf += "ClusterName=xanimtest\n";
  conf += "SlurmctldHost=localhost\n";
  conf += "SlurmUser=root\nSlurmdUser=root\n";
  conf += "AuthType=auth/munge\nCredType=cred/munge\n";
  conf += "AuthInfo=socket=" + socket + "\n";
  conf += "SlurmctldPort=" + std::to_string(*ctld_port) + "\n";
  conf += "SlurmdPort=" + std::to_string(node_ports[0]) + "\n";
  conf += "StateSaveLocation=" + (dir_ / "state").string() + "\n";
  conf += "SlurmdSpoolDir=" + (dir_ / "spool").string() + "/%n\n";
  conf += "SlurmctldPidFile=" + (dir_ / "run" / "slurmctld.pid").string() + "\n";
  conf += "SlurmdPidFile=" + (dir_ / "run").string() + "/slurmd-%n.pid\n";
  conf += "SlurmctldLogFile=" + (dir_ / "log" / "slurmctld.log").string() + "\n";
  conf += "SlurmdLogFile=" + (dir_ / "log").string() + "/slurmd-%n.log\n";
  // No cgroups on this machine: plain process tracking, no task containment.
  conf += "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n";
  conf += "JobAcctGatherType=jobacct_gather/none\n";
  if (o.accounting) {
    conf += "AccountingStorageType=accounting_storage/slurmdbd\n";
    conf += "AccountingStorageHost=localhost\n";
    conf += "AccountingStoragePort=" + std::to_string(*dbd_port) + "\n";
    // The munge socket for talking to slurmdbd (AuthInfo covers only the cluster's own RPCs).
    conf += "AccountingStoragePass=" + socket + "\n";
  } else {
    conf += "AccountingStorageType=accounting_storage/none\n";
  }
  conf += "JobCompType=jobcomp/none\nMpiDefault=none\nMailProg=/bin/true\n";
  conf += "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n";
  // Tasks start on the 1 s background tick instead of the default 3 s beat.
  conf += "SchedulerType=sched/backfill\nSchedulerParameters=batch_sched_delay=0\n";
  conf += "ReturnToService=2\nSlurmctldTimeout=30\nSlurmdTimeout=30\n";
  if (o.max_array_size > 0) conf += "MaxArraySize=" + std::to_string(o.max_array_size) + "\n";
  std::string nodes;
  for (int n = 1; n <= o.nodes; ++n) {
    conf += "NodeName=n" + std::to_string(n) + " NodeHostname=" + hostname +
            " NodeAddr=127.0.0.1 Port=" + std::to_string(node_ports[n - 1]) +
            " CPUs=" + std::to_string(o.cpus_per_node) + " State=UNKNOWN\n";
    fs::create_directories(dir_ / "spool" / ("n" + std::to_string(n)));
  }
  conf += "PartitionName=farm Nodes=n[1-" + std::to_string(o.nodes) +
          "] Default=YES MaxTime=INFINITE State=UP\n";
  write_text(this->conf(), conf);

  const std::vector<std::string> slurm_env = {"SLURM_CONF=" + this->conf()};
  if (o.accounting) {
    const fs::path db = dir_ / "db";
    fs::create_directories(db / "data");
    pid_files_.insert(pid_files_.begin(), {"mariadbd", db / "mysqld.pid"});
    // An empty data folder and no grant tables: the server starts in well under a second
    // instead of the seconds mariadb-install-db takes, and slurmdbd creates what it needs.
    auto server = spawn_background(
        {program("mariadbd"), "--no-defaults", "--datadir=" + (db / "data").string(),
         "--socket=" + (db / "mysql.sock").string(), "--pid-file=" + (db / "mysqld.pid").string(),
         "--skip-networking", "--skip-grant-tables", "--skip-log-bin", "--user=root",
         "--innodb-buffer-pool-size=16M", "--innodb-log-file-size=4M",
         "--innodb-flush-log-at-trx-commit=0"},
        db / "mariadbd.log", {});
    if (!server) return unexpected(server.error());
    mariadbd_pid_ = *server;
    // The socket appears before the server answers queries; a slurmdbd started in between
    // fails ("We should have gotten a result", seen under load): wait for the server's word.
    const auto ready = [&] {
      return read_text(db / "mariadbd.log").find("ready for connections") != std::string::npos;
    };
    if (!wait_until([&] { return ready() || finished(mariadbd_pid_); }, 30) || !ready() ||
        !fs::exists(db / "mysql.sock")) {
      return unexpected("mariadbd did not become ready for connections");
    }
    std::string dbd;
    dbd += "AuthType=auth/munge\nAuthInfo=socket=" + socket + "\n";
    dbd += "DbdHost=localhost\nDbdPort=" + std::to_string(*dbd_port) + "\n";
    dbd += "SlurmUser=root\n";
    dbd += "PidFile=" + (dir_ / "run" / "slurmdbd.pid").string() + "\n";
    dbd += "LogFile=" + (dir_ / "log" / "slurmdbd.log").string() + "\n";
    // "localhost" makes the MySQL client use a unix socket: MYSQL_UNIX_PORT names ours.
    dbd += "StorageType=accounting_storage/mysql\nStorageHost=localhost\nStorageUser=root\n";
    dbd += "StorageLoc=slurm_acct_db\n";
    const fs::path dbd_conf = dir_ / "etc" / "slurmdbd.conf";
    write_text(dbd_conf, dbd);
    fs::permissions(dbd_conf, fs::perms::owner_read | fs::perms::owner_write);  // required
    pid_files_.insert(pid_files_.begin(), {"slurmdbd", dir_ / "run" / "slurmdbd.pid"});
    ProcessOptions dbd_options = quick;
    // slurmdbd has no -f: it reads slurmdbd.conf beside $SLURM_CONF.
    dbd_options.env = {{"SLURM_CONF", this->conf()},
                       {"MYSQL_UNIX_PORT", (db / "mysql.sock").string()}};
    auto started = run_process({program("slurmdbd")}, dbd_options);
    if (!started || !started->succeeded()) {
      return unexpected("slurmdbd failed: " +
                        (started ? describe_failure(*started) : started.error().message));
    }
    if (!wait_until([&] { return port_accepts(*dbd_port); }, 30)) {
      return unexpected("slurmdbd does not listen on port " + std::to_string(*dbd_port));
    }
  }

  pid_files_.insert(pid_files_.begin(), {"slurmctld", dir_ / "run" / "slurmctld.pid"});
  auto ctld = run_process({program("slurmctld"), "-f", this->conf()}, quick);
  if (!ctld || !ctld->succeeded()) {
    return unexpected("slurmctld failed: " +
                      (ctld ? describe_failure(*ctld) : ctld.error().message));
  }
  for (const std::string& node : node_names()) {
    pid_files_.insert(pid_files_.begin(),
                      {"slurmd " + node, dir_ / "run" / ("slurmd-" + node + ".pid")});
    auto slurmd = run_process({program("slurmd"), "-f", this->conf(), "-N", node}, quick);
    if (!slurmd || !slurmd->succeeded()) {
      return unexpected("slurmd " + node + " failed: " +
                        (slurmd ? describe_failure(*slurmd) : slurmd.error().message));
    }
  }
  std::string last_states;
  const bool idle = wait_until(
      [&] {
        auto states = run({"sinfo", "-h", "-N", "-o", "%N|%T"}, 10);
        if (!states || !states->succeeded()) return false;
        last_states = states->out;
        int idle_nodes = 0;
        std::stringstream lines(states->out);
        for (std::string line; std::getline(lines, line);) {
          if (line.size() > 5 && line.substr(line.size() - 5) == "|idle") ++idle_nodes;
        }
        return idle_nodes == o.nodes;
      },
      60, 0.05);
  if (!idle) return unexpected("the nodes did not become idle; sinfo says:\n" + last_states);
  startup_s_ = seconds_since(t0);
  return ok();
}

SlurmCluster::~SlurmCluster() {
  (void)stop();
}

Expected<void> SlurmCluster::stop() {
  if (stopped_) return ok();
  stopped_ = true;
  const auto t0 = Clock::now();
  std::string problems;
  for (const auto& [name, file] : pid_files_) {
    const auto pid = read_pid(file);
    if (!pid) continue;  // never started, or already gone and its pid file removed
    if (finished(*pid) || !belongs_to(*pid, dir_)) continue;
    ::kill(*pid, SIGTERM);
    if (!wait_until([&] { return finished(*pid); }, 20)) {
      ::kill(*pid, SIGKILL);
      problems += name + " (pid " + std::to_string(*pid) + ") ignored SIGTERM for 20 s; ";
      wait_until([&] { return finished(*pid); }, 5);
    }
    if (*pid == mariadbd_pid_) {
      int status = 0;
      ::waitpid(mariadbd_pid_, &status, 0);
      mariadbd_pid_ = -1;
    }
  }
  if (mariadbd_pid_ > 0) {  // started, but its pid file never appeared
    ::kill(mariadbd_pid_, SIGKILL);
    int status = 0;
    ::waitpid(mariadbd_pid_, &status, 0);
  }
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
  if (ec) problems += "cannot remove " + dir_.string() + ": " + ec.message() + "; ";
  if (guard_fd_ >= 0) {
    ::close(guard_fd_);  // the guard finds nothing left to stop and exits
    guard_fd_ = -1;
    int status = 0;
    ::waitpid(guard_pid_, &status, 0);
  }
  stop_s_ = seconds_since(t0);
  if (!problems.empty()) return unexpected(problems);
  return ok();
}

std::vector<std::string> SlurmCluster::node_names() const {
  std::vector<std::string> names;
  for (int n = 1; n <= options_.nodes; ++n) {
    std::string name = "n";  // appended: "n" + std::string&& trips g++ 12's -Wrestrict
    name += std::to_string(n);
    names.push_back(name);
  }
  return names;
}

SlurmTools SlurmCluster::tools() const {
  SlurmTools t;
  t.sbatch = program("sbatch");
  t.squeue = program("squeue");
  t.sacct = program("sacct");
  t.scontrol = program("scontrol");
  t.process.timeout_s = 60;
  t.process.env = {{"SLURM_CONF", conf()}};
  return t;
}

Expected<ProcessResult> SlurmCluster::run(std::vector<std::string> argv, double timeout_s) const {
  argv[0] = program(argv[0]);
  ProcessOptions options;
  options.timeout_s = timeout_s;
  options.env = {{"SLURM_CONF", conf()}};
  return run_process(argv, options);
}

std::string SlurmCluster::log_tail(int lines) const {
  std::string out;
  std::error_code ec;
  for (const fs::path& log : {dir_ / "log" / "slurmctld.log", dir_ / "log" / "slurmdbd.log",
                              dir_ / "log" / "slurmd-n1.log", dir_ / "munge" / "munged.log",
                              dir_ / "db" / "mariadbd.log"}) {
    if (!fs::exists(log, ec)) continue;
    out += "--- " + log.string() + "\n" + tail(log, lines);
  }
  return out;
}

}  // namespace xanim::scenes::farm::test
