/**
 * @file depth_conversions_test.cpp
 * @brief Depth image and camera info conversions (REP 118 encodings, byte order) and their bad
 * inputs, each with the field its message names; the depth fields of the result messages.
 */
#include "physics_mapper/ros/depth_conversions.h"

#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
namespace
{
sensor_msgs::CameraInfo info(unsigned width = 4, unsigned height = 3)
{
  sensor_msgs::CameraInfo c;
  c.width = width;
  c.height = height;
  c.K = {500.0, 0.0, 1.5, 0.0, 510.0, 1.0, 0.0, 0.0, 1.0};
  return c;
}

sensor_msgs::Image metres(const std::vector<float>& values, unsigned width, unsigned height)
{
  sensor_msgs::Image image;
  image.width = width;
  image.height = height;
  image.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  image.step = width * 4;
  image.data.resize(values.size() * 4);
  std::memcpy(image.data.data(), values.data(), image.data.size());
  return image;
}

sensor_msgs::Image millimetres(const std::vector<std::uint16_t>& values, unsigned width, unsigned height,
                               bool big_endian = false)
{
  sensor_msgs::Image image;
  image.width = width;
  image.height = height;
  image.encoding = sensor_msgs::image_encodings::TYPE_16UC1;
  image.is_bigendian = big_endian ? 1 : 0;
  image.step = width * 2 + 2;  // padded rows
  image.data.assign(static_cast<std::size_t>(image.step) * height, 0xAB);
  for (unsigned v = 0; v < height; ++v)
    for (unsigned u = 0; u < width; ++u)
    {
      const std::uint16_t x = values[v * width + u];
      std::uint8_t* p = image.data.data() + v * image.step + 2 * u;
      p[big_endian ? 0 : 1] = static_cast<std::uint8_t>(x >> 8);
      p[big_endian ? 1 : 0] = static_cast<std::uint8_t>(x & 0xFF);
    }
  return image;
}

template <typename F>
core::InputError thrown(F f)
{
  try
  {
    f();
  }
  catch (const core::InputError& e)
  {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return core::InputError("", -1, "", "");
}

TEST(DepthConversions, CameraInfoToCamera)
{
  const core::Pose pose = core::Pose::fromXyzRpy(1, 2, 3, 0, 0, 0);
  const core::DepthCamera c = cameraFromMsg(info(), pose);
  EXPECT_EQ(c.fx, 500.0);
  EXPECT_EQ(c.fy, 510.0);
  EXPECT_EQ(c.cx, 1.5);
  EXPECT_EQ(c.cy, 1.0);
  EXPECT_EQ(c.width, 4);
  EXPECT_EQ(c.height, 3);
  EXPECT_EQ(c.pose.position.z(), 3.0);
}

TEST(DepthConversions, ThirtyTwoBitMetresAndSixteenBitMillimetres)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const core::DepthImage m =
      depthFromMsg(metres({1.0F, 2.5F, nan, 0.0F, -1.0F, inf, 0.75F, 1.0F, 1.0F, 1.0F, 1.0F, 1.0F}, 4, 3));
  ASSERT_EQ(m.depth.size(), 12u);
  EXPECT_EQ(m.at(1, 0), 2.5F);
  EXPECT_EQ(m.at(2, 1), 0.75F);
  // NaN, 0, negative and inf are all "no measurement" (0).
  EXPECT_EQ(m.at(2, 0), 0.0F);
  EXPECT_EQ(m.at(0, 1), 0.0F);
  EXPECT_EQ(m.at(1, 1), 0.0F);
  EXPECT_EQ(m.validCount(), 8u);

  const std::vector<std::uint16_t> mm = {1000, 0, 1234, 65535, 500, 500, 500, 500, 1, 2, 3, 4};
  for (bool big : {false, true})
  {
    const core::DepthImage d = depthFromMsg(millimetres(mm, 4, 3, big));
    EXPECT_FLOAT_EQ(d.at(0, 0), 1.0F) << big;
    EXPECT_EQ(d.at(1, 0), 0.0F);
    EXPECT_FLOAT_EQ(d.at(2, 0), 1.234F);
    EXPECT_FLOAT_EQ(d.at(3, 0), 65.535F);
    EXPECT_FLOAT_EQ(d.at(3, 2), 0.004F);
  }
}

TEST(DepthConversions, BadImagesNameTheirField)
{
  const core::Pose pose;
  core::DepthCamera camera;
  core::DepthImage depth;
  const sensor_msgs::Image good = metres(std::vector<float>(12, 1.0F), 4, 3);
  ASSERT_NO_THROW(depthInputFromMsgs(good, info(), pose, &camera, &depth));

  // Wrong size against the camera info.
  core::InputError e = thrown([&] { depthInputFromMsgs(good, info(8, 3), pose, &camera, &depth); });
  EXPECT_EQ(e.object(), "depth");
  EXPECT_EQ(e.field(), "width");
  EXPECT_NE(std::string(e.what()).find("camera's is 8"), std::string::npos) << e.what();
  e = thrown([&] { depthInputFromMsgs(good, info(4, 2), pose, &camera, &depth); });
  EXPECT_EQ(e.field(), "height");

  // Unknown encoding.
  sensor_msgs::Image rgb = good;
  rgb.encoding = sensor_msgs::image_encodings::RGB8;
  e = thrown([&] { depthFromMsg(rgb); });
  EXPECT_EQ(e.field(), "encoding");
  EXPECT_NE(std::string(e.what()).find("rgb8"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("16UC1"), std::string::npos) << e.what();

  // All invalid.
  const sensor_msgs::Image empty = metres(std::vector<float>(12, std::numeric_limits<float>::quiet_NaN()), 4, 3);
  e = thrown([&] { depthInputFromMsgs(empty, info(), pose, &camera, &depth); });
  EXPECT_EQ(e.object(), "depth");
  EXPECT_EQ(e.field(), "data");
  EXPECT_NE(std::string(e.what()).find("no valid pixel"), std::string::npos) << e.what();
  e = thrown(
      [&] { depthInputFromMsgs(millimetres(std::vector<std::uint16_t>(12, 0), 4, 3), info(), pose, &camera, &depth); });
  EXPECT_EQ(e.field(), "data");

  // Zero focal length.
  sensor_msgs::CameraInfo zero = info();
  zero.K[0] = 0.0;
  e = thrown([&] { depthInputFromMsgs(good, zero, pose, &camera, &depth); });
  EXPECT_EQ(e.object(), "camera_info");
  EXPECT_EQ(e.field(), "K[0] (fx)");
  EXPECT_NE(std::string(e.what()).find("focal length"), std::string::npos) << e.what();
  zero = info();
  zero.K[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown([&] { cameraFromMsg(zero, pose); }).field(), "K[4] (fy)");

  // A focal length that is finite and positive but whose rays do not fit the image (Embree aborted on them).
  sensor_msgs::CameraInfo tiny = info();
  tiny.K[0] = tiny.K[4] = 1e-20;
  e = thrown([&] { cameraFromMsg(tiny, pose); });
  EXPECT_EQ(e.field(), "K[0] (fx)");
  EXPECT_NE(std::string(e.what()).find("slope"), std::string::npos) << e.what();

  // A NUL or control character in the encoding is printed escaped, not cut off.
  sensor_msgs::Image nul = good;
  nul.encoding = std::string("32F\0C1", 6);
  e = thrown([&] { depthFromMsg(nul); });
  EXPECT_EQ(e.field(), "encoding");
  EXPECT_NE(std::string(e.what()).find("32F\\x00C1"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find('\0'), std::string::npos);

  // Data shorter than step * height, step shorter than a row, binning.
  sensor_msgs::Image cut = good;
  cut.data.resize(cut.data.size() - 1);
  EXPECT_EQ(thrown([&] { depthFromMsg(cut); }).field(), "data");
  sensor_msgs::Image narrow = good;
  narrow.step = 8;
  EXPECT_EQ(thrown([&] { depthFromMsg(narrow); }).field(), "step");
  sensor_msgs::CameraInfo binned = info();
  binned.binning_x = 2;
  EXPECT_EQ(thrown([&] { cameraFromMsg(binned, pose); }).field(), "binning_x/binning_y");
}

TEST(DepthConversions, RenderedImageToMessageAndBack)
{
  core::DepthImage image;
  image.width = 2;
  image.height = 2;
  image.depth = {1.0F, 0.0F, 2.0F, 3.0F};
  std_msgs::Header header;
  header.frame_id = "camera_optical";
  const sensor_msgs::Image msg = toMsg(image, header);
  EXPECT_EQ(msg.encoding, "32FC1");
  EXPECT_EQ(msg.header.frame_id, "camera_optical");
  float second;
  std::memcpy(&second, msg.data.data() + 4, 4);
  EXPECT_TRUE(std::isinf(second));  // no return (REP 118)
  const core::DepthImage back = depthFromMsg(msg);
  EXPECT_EQ(back.depth, image.depth);
}

TEST(DepthConversions, ResultMessagesCarryTheDepthFit)
{
  EXPECT_EQ(SearchNode::MISMATCH, static_cast<int>(core::Outcome::kMismatch));
  core::TraceEntry entry;
  entry.outcome = core::Outcome::kMismatch;
  entry.depth_fit = 0.42;
  const SearchNode node = toMsg(entry);
  EXPECT_EQ(node.outcome, SearchNode::MISMATCH);
  EXPECT_EQ(node.depth_fit, 0.42);
  core::SearchResult result;
  result.depth_fit = 0.9;
  result.rejected_mismatch = 3;
  const ConfigurationResult msg = toMsg(result, {}, std_msgs::Header());
  EXPECT_EQ(msg.depth_fit, 0.9);
  EXPECT_EQ(msg.rejected_mismatch, 3u);
  EXPECT_EQ(toMsg(core::TraceEntry()).depth_fit, -1.0);  // not scored
}

}  // namespace
}  // namespace physics_mapper

TEST(DepthConversions, DepthFrameIsCheckedBeforeTf)
{
  using physics_mapper::checkDepthFrame;
  EXPECT_NO_THROW(checkDepthFrame("camera_depth_optical_frame"));
  const auto field = [](const std::string& frame)
  {
    try
    {
      checkDepthFrame(frame);
    }
    catch (const physics_mapper::core::InputError& e)
    {
      EXPECT_EQ(e.object(), "depth");
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(field("").find("header.frame_id"), std::string::npos);
  const std::string slash = field("/camera");
  EXPECT_NE(slash.find("header.frame_id"), std::string::npos) << slash;
  EXPECT_NE(slash.find("must not start with '/'"), std::string::npos) << slash;
  const std::string nul = field(std::string("cam\0era", 7));
  EXPECT_NE(nul.find("cam\\x00era"), std::string::npos) << nul;
  EXPECT_NE(nul.find("control character"), std::string::npos) << nul;
}
