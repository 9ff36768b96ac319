// The handle interface: debounced buttons (a bouncing contact makes one press, a long press once, the stop
// button at once) and the cue patterns (each distinct by sound alone and by touch alone).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "mission/handle_ui.hpp"

namespace gd {
namespace {
using mission::ButtonEvent;
using mission::Cue;

struct Feed {
  mission::ButtonDebouncer deb{30, 2000};
  std::vector<mission::ButtonEdge> all;
  void at(std::int64_t t, bool go, bool stop = false, bool select = false) {
    mission::FixedVector<mission::ButtonEdge, 16> out;
    deb.sample(t, {go, stop, select}, out);
    for (const auto& e : out) all.push_back(e);
  }
};

TEST(HandleUi, ABouncingPressIsOnePress) {
  Feed f;
  std::int64_t t = 0;
  for (; t < 100; t += 5) f.at(t, false);
  for (int k = 0; k < 8; ++k, t += 2) f.at(t, k % 2 == 0);  // contact bounce for 16 ms
  for (; t < 400; t += 5) f.at(t, true);
  for (int k = 0; k < 6; ++k, t += 2) f.at(t, k % 2 == 1);  // bounce on release
  for (; t < 700; t += 5) f.at(t, false);
  ASSERT_EQ(f.all.size(), 2u);
  EXPECT_EQ(f.all[0].event, ButtonEvent::down);
  EXPECT_EQ(f.all[1].event, ButtonEvent::press);
  EXPECT_GE(f.all[0].t_ms, 116 + 30);  // only after the level held for the debounce time
}

TEST(HandleUi, ShortGlitchesAreNotPresses) {
  Feed f;
  for (std::int64_t t = 0; t < 1000; t += 5) f.at(t, (t / 5) % 7 == 0);  // 5 ms spikes
  EXPECT_TRUE(f.all.empty());
}

TEST(HandleUi, LongPressOnceAndNoShortPressAfterIt) {
  Feed f;
  std::int64_t t = 0;
  for (; t < 3000; t += 10) f.at(t, false, false, true);
  for (; t < 3200; t += 10) f.at(t, false, false, false);
  int longs = 0, shorts = 0, downs = 0;
  for (const auto& e : f.all) {
    EXPECT_EQ(e.button, hal::Button::select);
    longs += e.event == ButtonEvent::long_press;
    shorts += e.event == ButtonEvent::press;
    downs += e.event == ButtonEvent::down;
  }
  EXPECT_EQ(longs, 1);
  EXPECT_EQ(shorts, 0);
  EXPECT_EQ(downs, 1);
}

TEST(HandleUi, StopActsOnTheDownEdge) {
  Feed f;
  std::int64_t t = 0;
  for (; t < 50; t += 5) f.at(t, false, false);
  for (; t < 150; t += 5) f.at(t, false, true);
  ASSERT_FALSE(f.all.empty());
  EXPECT_EQ(f.all[0].button, hal::Button::stop);
  EXPECT_EQ(f.all[0].event, ButtonEvent::down);
  EXPECT_LE(f.all[0].t_ms, 50 + 35);  // within the debounce time of the press, not at its release
}

// The on/off signature of one output over a pattern: run lengths, rounded to 10 ms.
std::string signature(const mission::Pattern& p, bool buzzer) {
  std::string s;
  bool level = false;
  int run = 0;
  auto flush = [&] {
    if (!run) return;
    s += level ? '+' : '-';
    s += std::to_string(run / 10);
    s += ' ';
  };
  for (const auto& st : p) {
    const bool l = buzzer ? st.buzzer : st.vibration;
    if (l != level) { flush(); level = l; run = 0; }
    run += st.ms;
  }
  flush();
  return s;
}

TEST(HandleUi, EveryCueIsDistinctBySoundAloneAndByTouchAlone) {
  std::set<std::string> sound, touch;
  int n = 0;
  for (int c = 1; c < mission::kCueCount; ++c) {
    const mission::Pattern p = mission::pattern_of(static_cast<Cue>(c), 3);
    ASSERT_FALSE(p.empty()) << mission::to_string(static_cast<Cue>(c));
    sound.insert(signature(p, true));
    touch.insert(signature(p, false));
    ++n;
  }
  EXPECT_EQ(static_cast<int>(sound.size()), n);
  EXPECT_EQ(static_cast<int>(touch.size()), n);
  // Route numbers 1..9 differ from each other too, by their pulse count.
  for (int k = 1; k <= 9; ++k) {
    int pulses = 0;
    for (const auto& st : mission::pattern_of(Cue::route_number, k)) pulses += st.buzzer && st.vibration;
    EXPECT_EQ(pulses, k);
  }
}

TEST(HandleUi, PlayerFollowsThePatternAndPriorities) {
  mission::CuePlayer pl;
  bool bz = false, vib = false;
  pl.play(Cue::acknowledged, 1000);
  pl.update(1010, bz, vib);
  EXPECT_TRUE(bz && vib);
  pl.update(1100, bz, vib);
  EXPECT_FALSE(bz || vib);
  pl.update(1400, bz, vib);
  EXPECT_EQ(pl.playing(), Cue::none);  // a one-shot ends
  pl.play(Cue::fault, 2000);
  pl.play(Cue::acknowledged, 2010);  // lower priority: ignored
  EXPECT_EQ(pl.playing(), Cue::fault);
  pl.update(2000 + 3000 + 50, bz, vib);  // the fault repeats: 3 s period, on at its start
  EXPECT_TRUE(bz);
  EXPECT_EQ(pl.playing(), Cue::fault);
  pl.stop();
  pl.update(9000, bz, vib);
  EXPECT_FALSE(bz || vib);
}

}  // namespace
}  // namespace gd
