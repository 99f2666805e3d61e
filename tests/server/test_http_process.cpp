// `sylva serve` as a process: SIGTERM stops accepting, finishes the render in flight and
// exits 0; `sylva health` probes it.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <future>
#include <regex>

#include "server_support.h"

extern char** environ;

namespace {

struct Child {
    pid_t pid = -1;
    int out = -1;  // read end of its stdout
};

Child spawn(const std::vector<std::string>& args) {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    Child c;
    EXPECT_EQ(posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    c.out = fds[0];
    return c;
}

// Reads the child's output until `re` matches (or it ends); returns the match group 1.
std::string wait_for(int fd, const std::regex& re, std::string& log) {
    char buf[512];
    std::smatch m;
    for (;;) {
        const auto n = ::read(fd, buf, sizeof buf);
        if (n <= 0) return "";
        log.append(buf, static_cast<std::size_t>(n));
        if (std::regex_search(log, m, re)) return m[1];
    }
}

}  // namespace

TEST(HttpProcess, SigtermFinishesInFlightRendersAndExitsZero) {
    Child c = spawn({SYLVA_BINARY, "--assets", SYLVA_TEST_ASSETS, "serve", "--port", "0"});
    std::string log;
    const std::string port = wait_for(c.out, std::regex(R"(listening on http://127\.0\.0\.1:(\d+))"), log);
    ASSERT_FALSE(port.empty()) << log;
    wait_for(c.out, std::regex(R"((render worker ready))"), log);
    EXPECT_EQ(std::system((std::string(SYLVA_BINARY) + " health --port " + port).c_str()), 0);

    auto render = std::async(std::launch::async, [&] {
        httplib::Client cl("127.0.0.1", std::stoi(port));
        cl.set_read_timeout(60, 0);
        auto r = cl.Post("/v1/render", R"({"forest": {"trees": 300}, "image": {"width": 1280, "height": 720}})", "application/json");
        return r ? r->status : -1;
    });
    // Let the request reach the worker, then ask the service to stop.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_EQ(::kill(c.pid, SIGTERM), 0);
    EXPECT_EQ(render.get(), 200) << "the render in flight is finished, not dropped";
    int status = 0;
    ASSERT_EQ(::waitpid(c.pid, &status, 0), c.pid);
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    char buf[4096];
    while (::read(c.out, buf, sizeof buf) > 0) log.append(buf);
    ::close(c.out);
    EXPECT_NE(log.find("draining"), std::string::npos) << log;
    // Gone: the health probe fails now.
    EXPECT_NE(std::system((std::string(SYLVA_BINARY) + " health --port " + port + " 2>/dev/null").c_str()), 0);
}

TEST(HttpProcess, BadEnvironmentIsAClearError) {
    Child c = ::setenv("SYLVA_QUEUE", "lots", 1) == 0
                  ? spawn({SYLVA_BINARY, "--assets", SYLVA_TEST_ASSETS, "serve", "--port", "0"})
                  : Child{};
    ::unsetenv("SYLVA_QUEUE");
    std::string log;
    char buf[512];
    for (;;) {
        const auto n = ::read(c.out, buf, sizeof buf);
        if (n <= 0) break;
        log.append(buf, static_cast<std::size_t>(n));
    }
    int status = 0;
    ::waitpid(c.pid, &status, 0);
    EXPECT_NE(WEXITSTATUS(status), 0);
    EXPECT_NE(log.find("SYLVA_QUEUE must be an integer in [1, 1024], got 'lots'"), std::string::npos) << log;
}
