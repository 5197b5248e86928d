#include "clients/load/echo_process.h"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace conav::load {

EchoProcess::EchoProcess() {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("cannot make a pipe for the echo process");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  const char* argv[] = {"conav-load", "serve-echo", "--listen", "127.0.0.1:0", nullptr};
  const int err = posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr,
                              const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (err != 0) {
    close(out[0]);
    throw std::runtime_error(std::string("cannot start the echo process: ") + std::strerror(err));
  }
  FILE* from_child = fdopen(out[0], "r");
  char line[256] = {0};
  const bool said = from_child != nullptr && std::fgets(line, sizeof line, from_child) != nullptr;
  if (from_child != nullptr) std::fclose(from_child);  // It writes nothing more.
  const std::string text = said ? line : "";
  const std::size_t at = text.find(kEchoListeningLine);
  if (at == std::string::npos) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    throw std::runtime_error("the echo process did not say where it listens");
  }
  address_ = text.substr(at + std::strlen(kEchoListeningLine));
  while (!address_.empty() && (address_.back() == '\n' || address_.back() == '\r')) {
    address_.pop_back();
  }
}

EchoProcess::~EchoProcess() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  waitpid(pid_, nullptr, 0);
}

}  // namespace conav::load
