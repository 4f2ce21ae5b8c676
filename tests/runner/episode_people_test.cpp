// The realistic world's people in the episode's camera (issue #19): each is drawn where it is
// at the frame's time, as a blue-grey cylinder. Truth: the person's bearing from the true pose
// against the camera's field of view, in an empty hall (nothing can hide it).
#include <gtest/gtest.h>

#include <cmath>

#include "marblebot/runner/episode.h"
#include "marblebot/sim/camera.h"

namespace marblebot {
namespace {

// Stands still and wants every frame.
class Watcher : public Behaviour {
 public:
  bool wantsFrame(double) const override { return true; }
  std::optional<VelocityCommand> decide(const Perception&) override { return VelocityCommand{}; }
};

// Pixels below the image's middle row whose blue exceeds their red by 10 grey levels: the
// people's clothes (blue-grey, even in shade); the renderer's floor and walls are grey with
// blue below red, and its sky is above the horizon.
int bluishPixelsBelowHorizon(const CameraImage& image) {
  int count = 0;
  for (int row = image.height / 2; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col) {
      const std::uint8_t* p = &image.bgr[(static_cast<std::size_t>(row) * image.width + col) * 3];
      if (p[0] > p[2] + 10) ++count;
    }
  return count;
}

TEST(EpisodePeople, TheCameraSeesPeopleWhereTheyAre) {
  const OccupancyGrid hall(240, 160, 0.05, {0.0, 0.0});  // 12 x 8 m
  EpisodeSpec spec;
  spec.grid = &hall;
  spec.start = {6.0, 4.0, 0.0};
  spec.camera = true;
  spec.max_ticks = 6000;
  Config& c = spec.config;
  c.marbles.count = 0;
  c.world.profile = "realistic";
  c.world.people = 1;
  c.world.person_pause_s = 0.5;
  c.world.unmapped_boxes = 0;
  c.world.moved_obstacle_share = 0.0;
  c.world.closed_door_share = 0.0;
  c.world.distractor_red_objects = 0;
  c.world.distractor_spheres = 0;
  c.world.camera_noise_stddev = 0.0;
  c.world.camera_gain_stddev = 0.0;
  c.world.camera_offset_stddev = 0.0;
  c.world.camera_blur_px_per_rad_s = 0.0;
  Episode episode(spec, std::make_unique<Watcher>());
  const Simulator& sim = episode.simulator();
  ASSERT_EQ(sim.people().size(), 1u);
  int seen = 0, unseen = 0;
  for (int tick = 0; tick < 6000; ++tick) {
    episode.step();
    if (tick % 10 != 0) continue;
    const Person& person = sim.people()[0];
    const Pose2 robot = sim.truePose();
    const double dx = person.position.x - robot.x, dy = person.position.y - robot.y;
    const double bearing = std::abs(angleDifference(std::atan2(dy, dx), robot.theta));
    const double half_width = std::asin(std::min(1.0, person.radius_m / std::hypot(dx, dy)));
    ASSERT_NE(episode.lastFrame(), nullptr);
    const int bluish = bluishPixelsBelowHorizon(*episode.lastFrame());
    if (bearing + half_width < 0.5 * c.camera.hfov_rad - 0.05) {
      EXPECT_GT(bluish, 20) << "t " << sim.time() << " bearing " << bearing << " at "
                            << std::hypot(dx, dy) << " " << person.position.x << ","
                            << person.position.y;
      ++seen;
    } else if (bearing - half_width > 0.5 * c.camera.hfov_rad + 0.3) {
      EXPECT_EQ(bluish, 0) << "t " << sim.time() << " bearing " << bearing;
      ++unseen;
    }
  }
  EXPECT_GT(seen, 10);  // the test meets both cases
  EXPECT_GT(unseen, 10);
}

}  // namespace
}  // namespace marblebot
