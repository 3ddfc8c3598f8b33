// The coordinator's thread grants to a running worker: the newest whole grant wins, partial and
// garbled lines change nothing, and a worker that is gone costs the coordinator nothing (no
// SIGPIPE, no blocking).
#include "sched/thread_grant.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

namespace sched {
namespace {

class ThreadGrant : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds_), 0); }
  void TearDown() override {
    for (const int fd : fds_) {
      if (fd >= 0) ::close(fd);
    }
  }
  void raw(const std::string& text) const {
    ASSERT_EQ(::write(fds_[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  }
  int fds_[2] = {-1, -1};
};

TEST_F(ThreadGrant, TheWorkerSeesItsStartUntilAGrantComesThenTheNewest) {
  ThreadGrantSender sender(fds_[1], 1);
  ThreadGrantReceiver receiver(fds_[0], 1);
  EXPECT_EQ(receiver.latest(), 1) << "nothing sent: the threads it started on";
  EXPECT_TRUE(sender.send(3));
  EXPECT_TRUE(sender.send(2));
  EXPECT_EQ(sender.last_sent(), 2);
  EXPECT_EQ(receiver.latest(), 2) << "two grants waiting: the newer one";
  EXPECT_EQ(receiver.latest(), 2) << "and it stays";
}

TEST_F(ThreadGrant, TheSameGrantTwiceIsSentOnce) {
  ThreadGrantSender sender(fds_[1], 2);
  EXPECT_FALSE(sender.send(2)) << "the worker already runs on 2";
  EXPECT_TRUE(sender.send(4));
  EXPECT_FALSE(sender.send(4));
}

TEST_F(ThreadGrant, APartialLineWaitsForItsEnd) {
  ThreadGrantReceiver receiver(fds_[0], 1);
  raw("1");
  EXPECT_EQ(receiver.latest(), 1);
  raw("2");
  EXPECT_EQ(receiver.latest(), 1) << "'12' is not whole yet";
  raw("\n");
  EXPECT_EQ(receiver.latest(), 12);
}

TEST_F(ThreadGrant, GarbledGrantsChangeNothing) {
  ThreadGrantReceiver receiver(fds_[0], 3);
  raw("0\n-2\nfour\n7x\n\n99999999999999999999999\n");
  EXPECT_EQ(receiver.latest(), 3);
  raw("5\n");
  EXPECT_EQ(receiver.latest(), 5) << "a good line after garbage still counts";
}

TEST_F(ThreadGrant, AWorkerThatIsGoneCostsTheCoordinatorNothing) {
  ThreadGrantSender sender(fds_[1], 1);
  ::close(fds_[0]);
  fds_[0] = -1;
  // Without MSG_NOSIGNAL this would kill the test with SIGPIPE.
  EXPECT_FALSE(sender.send(2));
  EXPECT_EQ(sender.last_sent(), 1) << "not sent, not counted";
}

TEST_F(ThreadGrant, ACoordinatorThatIsGoneLeavesTheLastGrant) {
  ThreadGrantReceiver receiver(fds_[0], 1);
  raw("2\n");
  ::close(fds_[1]);
  fds_[1] = -1;
  EXPECT_EQ(receiver.latest(), 2);
  EXPECT_EQ(receiver.latest(), 2);
}

}  // namespace
}  // namespace sched
