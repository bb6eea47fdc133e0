// crash_writer KIND FOLDER: says "ready", then saves versions 1, 2, 1, 2, ... of KIND's file in FOLDER until it is
// killed (the kill harness, crash_safety_test.cpp). With --fsize-limit BYTES it first caps the file size it may write
// (RLIMIT_FSIZE, SIGXFSZ ignored: the write fails as on a full disk), saves once and exits 3 when the save failed, 0
// when it succeeded.
#include "tests/engine/reliability/versioned_writes.h"

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <sys/resource.h>

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: crash_writer KIND FOLDER [--fsize-limit BYTES]\n");
    return 2;
  }
  const std::string kind = argv[1];
  const std::string folder = argv[2];
  if (argc == 5) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{std::stoul(argv[4]), std::stoul(argv[4])};
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) {
      std::perror("setrlimit");
      return 2;
    }
    try {
      pomeseg::test::writeVersion(kind, folder, 2);
    } catch (const std::exception& e) {
      std::printf("%s\n", e.what());
      return 3;
    }
    return 0;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  for (int i = 0;; ++i) {
    pomeseg::test::writeVersion(kind, folder, 1 + i % 2);
  }
}
