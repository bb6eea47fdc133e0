#include "tests/support/local_slurm.h"

#include <fstream>
#include <netinet/in.h>
#include <random>
#include <signal.h>
#include <sstream>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

namespace pomeseg::test {
namespace {

namespace fs = std::filesystem;

/// A TCP port nothing listens on now (the kernel's pick for port 0).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t size = sizeof address;
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) == 0) {
    port = ntohs(address.sin_port);
  }
  ::close(fd);
  return port;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void stopByPidFile(const fs::path& pidFile) {
  std::ifstream in(pidFile);
  pid_t pid = 0;
  if (!(in >> pid) || pid <= 1) {
    return;
  }
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 50 && ::kill(pid, 0) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (::kill(pid, 0) == 0) {
    ::kill(pid, SIGKILL);
  }
}

}  // namespace

LocalSlurm::LocalSlurm() {
  for (const char* daemon : {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/bin/sbatch"}) {
    if (!fs::exists(daemon)) {
      why_ = std::string(daemon) + " is not installed (Debian packages slurm-wlm and munge; scripts/setup-debian12.sh)";
      return;
    }
  }
  if (::geteuid() != 0) {
    why_ = "a one-node Slurm on loopback needs root (SlurmUser=root), and this test runs as another user";
    return;
  }
  const fs::path t = dir_.path();
  for (const char* sub : {"etc", "spool", "state", "log", "munge/run"}) {
    fs::create_directories(t / sub);
  }
  {
    std::random_device device;
    std::ofstream key(t / "munge" / "munge.key", std::ios::binary);
    for (int i = 0; i < 1024; ++i) {
      key.put(static_cast<char>(device() & 0xFFU));
    }
  }
  fs::permissions(t / "munge" / "munge.key", fs::perms::owner_read);
  const std::string socket = (t / "munge" / "run" / "munge.socket").string();
  const ProcessResult munged =
      runProcess("/usr/sbin/munged", {"--key-file=" + (t / "munge" / "munge.key").string(), "--socket=" + socket,
                                      "--pid-file=" + (t / "munge" / "run" / "munged.pid").string(),
                                      "--log-file=" + (t / "log" / "munged.log").string(),
                                      "--seed-file=" + (t / "munge" / "seed").string()});
  if (munged.exitCode != 0) {
    why_ = "munged did not start: " + munged.err;
    return;
  }
  const int controllerPort = freePort();
  int nodePort = freePort();
  while (nodePort == controllerPort) {
    nodePort = freePort();
  }
  const unsigned cpus = std::max(1U, std::thread::hardware_concurrency());
  std::ofstream(t / "etc" / "slurm.conf")
      << "ClusterName=pomeseg-test\n"
         "SlurmctldHost=localhost\n"
         "SlurmUser=root\n"
         "SlurmctldPort="
      << controllerPort
      << "\n"
         "SlurmdPort="
      << nodePort
      << "\n"
         "AuthType=auth/munge\n"
         "AuthInfo=socket="
      << socket
      << "\n"
         "CredType=cred/munge\n"
         "StateSaveLocation="
      << (t / "state").string()
      << "\n"
         "SlurmdSpoolDir="
      << (t / "spool").string()
      << "\n"
         "SlurmctldPidFile="
      << (t / "slurmctld.pid").string()
      << "\n"
         "SlurmdPidFile="
      << (t / "slurmd.pid").string()
      << "\n"
         "SlurmctldLogFile="
      << (t / "log" / "slurmctld.log").string()
      << "\n"
         "SlurmdLogFile="
      << (t / "log" / "slurmd.log").string()
      << "\n"
         "ProctrackType=proctrack/linuxproc\n"
         "TaskPlugin=task/none\n"
         "SchedulerType=sched/backfill\n"
         "SelectType=select/cons_tres\n"
         "SelectTypeParameters=CR_Core\n"
         "ReturnToService=2\n"
         "MpiDefault=none\n"
         "JobAcctGatherType=jobacct_gather/none\n"
         "NodeName=localhost CPUs="
      << cpus
      << " RealMemory=4000 State=UNKNOWN\n"
         "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
  const auto env = environment();
  const ProcessResult controller = runProcess("/usr/sbin/slurmctld", {"-c"}, std::chrono::seconds(30), env);
  const ProcessResult node = runProcess("/usr/sbin/slurmd", {}, std::chrono::seconds(30), env);
  if (controller.exitCode != 0 || node.exitCode != 0) {
    why_ = "slurmctld / slurmd did not start: " + controller.err + node.err + logs();
    stop();
    return;
  }
  for (int i = 0; i < 100; ++i) {
    const ProcessResult info = run("/usr/bin/sinfo", {"-h", "-o", "%T"}, std::chrono::seconds(10));
    if (info.exitCode == 0 && info.out.find("idle") != std::string::npos) {
      available_ = true;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  why_ = "the node did not become idle in 20 s: " + logs();
  stop();
}

LocalSlurm::~LocalSlurm() {
  stop();
}

void LocalSlurm::stop() {
  const fs::path t = dir_.path();
  if (fs::exists(t / "slurmctld.pid")) {
    (void)run("/usr/bin/scancel", {"--quiet", "--user=root"}, std::chrono::seconds(10));
  }
  stopByPidFile(t / "slurmd.pid");
  stopByPidFile(t / "slurmctld.pid");
  stopByPidFile(t / "munge" / "run" / "munged.pid");
  fs::remove(t / "slurmd.pid");
  fs::remove(t / "slurmctld.pid");
  fs::remove(t / "munge" / "run" / "munged.pid");
}

std::map<std::string, std::string> LocalSlurm::environment() const {
  return {{"SLURM_CONF", (dir_.path() / "etc" / "slurm.conf").string()}};
}

ProcessResult LocalSlurm::run(const fs::path& program, const std::vector<std::string>& args,
                              std::chrono::seconds timeout) const {
  return runProcess(program, args, timeout, environment());
}

std::string LocalSlurm::logs() const {
  return "\n--- slurmctld.log\n" + slurp(dir_.path() / "log" / "slurmctld.log") + "\n--- slurmd.log\n" +
         slurp(dir_.path() / "log" / "slurmd.log");
}

}  // namespace pomeseg::test
