// Which instances lose their torque writer (server/dds/torque_writers.h), on plain handles: the
// writer-by-samples rule sleighd always had, and the registration rule that catches a lockstep
// controller killed before its first answer (its writer lapses without having written).
#include <gtest/gtest.h>

#include "sleigh/server/dds/torque_writers.h"

namespace sleigh::server::dds {
namespace {

using Ids = std::vector<std::string>;
constexpr TorqueWriters::Participant kP = 11, kQ = 12;  // two client processes
constexpr TorqueWriters::Writer kW = 101, kX = 102, kY = 103;

TEST(TorqueWriters, AWriterThatLapsesLosesTheInstancesItWrote) {
  TorqueWriters book;
  book.Alive(kW, kP);
  book.Wrote(kW, kP, "b");
  book.Wrote(kW, kP, "c");
  EXPECT_EQ(book.NotAlive(kW), (Ids{"b", "c"}));
}

TEST(TorqueWriters, AnInstanceAnotherAliveWriterDrivesKeepsItsWriter) {
  TorqueWriters book;
  book.Wrote(kW, kP, "b");
  book.Wrote(kX, kQ, "b");
  EXPECT_EQ(book.NotAlive(kW), Ids{});
  EXPECT_EQ(book.NotAlive(kX), Ids{"b"});
}

// The bug: registered, killed before the first answer. Its writer wrote nothing, so by samples
// alone its lapse named no instance.
TEST(TorqueWriters, ARegisteredControllerWhoseWriterLapsesBeforeItsFirstAnswerIsLost) {
  TorqueWriters book;
  book.Alive(kW, kP);
  book.Registered(kP, "b");
  EXPECT_EQ(book.NotAlive(kW), Ids{"b"});
  EXPECT_EQ(book.registrations(), 0u);  // reported once
  EXPECT_EQ(book.Gone(kW), Ids{});
}

TEST(TorqueWriters, AnotherBlankAliveWriterOfTheParticipantKeepsTheRegistrationUntilItGoesToo) {
  TorqueWriters book;
  book.Alive(kW, kP);
  book.Alive(kX, kP);
  book.Registered(kP, "b");
  book.Registered(kP, "c");
  EXPECT_EQ(book.NotAlive(kW), Ids{});  // X may be b's writer
  EXPECT_EQ(book.NotAlive(kX), (Ids{"b", "c"}));
}

TEST(TorqueWriters, AWriterThatHasWrittenDoesNotShieldTheOtherRegistrationsOfItsParticipant) {
  TorqueWriters book;
  book.Alive(kW, kP);
  book.Alive(kX, kP);
  book.Registered(kP, "b");
  book.Registered(kP, "c");
  book.Wrote(kX, kP, "c");
  EXPECT_EQ(book.NotAlive(kW), Ids{"b"});  // c is X's, and X is alive
  EXPECT_EQ(book.NotAlive(kX), Ids{"c"});
}

TEST(TorqueWriters, ARegistrationAnAliveWriterOfAnotherParticipantDrivesIsNotLost) {
  TorqueWriters book;
  book.Alive(kW, kP);
  book.Registered(kP, "b");
  book.Wrote(kY, kQ, "b");
  EXPECT_EQ(book.NotAlive(kW), Ids{});
}

// A writer that lapsed before the registration arrived (a slow registration on a loaded
// machine): the controller may be alive and revive it with its first answer, so nothing is lost
// then; if it is dead, its participant's lease removes the writer, and that loses it.
TEST(TorqueWriters, ARegistrationAfterTheLapseIsLostWhenTheWriterGoes) {
  TorqueWriters book;
  book.Alive(kW, kP);
  EXPECT_EQ(book.NotAlive(kW), Ids{});
  book.Registered(kP, "b");
  EXPECT_EQ(book.Gone(kW), Ids{"b"});
}

TEST(TorqueWriters, ARegistrationAfterTheLapseIsKeptWhenTheWriterComesBackAndAnswers) {
  TorqueWriters book;
  book.Alive(kW, kP);
  EXPECT_EQ(book.NotAlive(kW), Ids{});
  book.Registered(kP, "b");
  book.Alive(kW, kP);  // its first write
  book.Wrote(kW, kP, "b");
  EXPECT_EQ(book.NotAlive(kW), Ids{"b"});  // and when it lapses later, b is lost
}

TEST(TorqueWriters, EachLossIsReportedOnceAndAWriterThatComesBackIsTrackedAnew) {
  TorqueWriters book;
  book.Wrote(kW, kP, "b");
  EXPECT_EQ(book.NotAlive(kW), Ids{"b"});
  EXPECT_EQ(book.NotAlive(kW), Ids{});
  EXPECT_EQ(book.Gone(kW), Ids{});
  TorqueWriters again;
  again.Wrote(kW, kP, "b");
  EXPECT_EQ(again.NotAlive(kW), Ids{"b"});
  again.Alive(kW, kP);
  again.Wrote(kW, kP, "b");
  EXPECT_EQ(again.Gone(kW), Ids{"b"});  // deleted while alive
}

// A sample still in the reader when its writer went is taken afterwards: it must not make a
// ghost writer that keeps the instance "driven" when its real writer lapses.
TEST(TorqueWriters, ALateSampleOfAGoneWriterDoesNotBringItBack) {
  TorqueWriters book;
  book.Wrote(kW, kP, "b");
  book.Wrote(kX, kQ, "b");
  EXPECT_EQ(book.Gone(kW), Ids{});
  book.Wrote(kW, kP, "b");
  EXPECT_FALSE(book.Knows(kW));
  EXPECT_EQ(book.NotAlive(kX), Ids{"b"});
}

TEST(TorqueWriters, UnregisteringOrARegistrationByAnotherParticipantForgetsTheRegistration) {
  TorqueWriters book;
  book.Alive(kW, kP);
  book.Registered(kP, "b");
  book.Unregistered(kP, "b");
  book.Registered(kP, "c");
  book.Registered(kQ, "c");    // the last registration of an id counts, as in the barrier
  book.Unregistered(kP, "c");  // not P's any more
  EXPECT_EQ(book.NotAlive(kW), Ids{});
  EXPECT_EQ(book.registrations(), 1u);
}

TEST(TorqueWriters, AnUnknownParticipantRegistersNothing) {
  TorqueWriters book;
  book.Alive(kW, 0);
  book.Registered(0, "b");
  EXPECT_EQ(book.registrations(), 0u);
  EXPECT_EQ(book.NotAlive(kW), Ids{});
}

}  // namespace
}  // namespace sleigh::server::dds
