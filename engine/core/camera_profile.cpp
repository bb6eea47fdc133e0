#include "engine/core/camera_profile.h"

#include "engine/core/error.h"

#include <algorithm>

namespace pomeseg::core {
namespace {

CameraIntrinsics pinhole(int width, int height, double f, double depthScale) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = f;
  k.fy = f;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  k.depthScale = depthScale;
  return k;
}

/// Active stereo's RMS depth error (Grunnet-Jepsen, Sweetser, Woodfill, "Tuning depth cameras for best
/// performance", Intel white paper, 2018): σ(z) = z² · subpixel / (f · baseline), subpixel ≈ 0.08 px.
double stereoQuadratic(double focalPx, double baselineM) {
  return 0.08 / (focalPx * baselineM);
}

std::vector<CameraProfile> makeProfiles() {
  std::vector<CameraProfile> all;
  {
    CameraProfile p;
    p.name = "sr300";
    p.description = "Intel RealSense SR300 (coded light, 640×480 depth)";
    p.technology = DepthTechnology::StructuredLight;
    p.depth = sr300Intrinsics();
    p.minRange = 0.2;
    p.maxRange = 1.5;
    p.typicalRange = 0.45;
    p.noiseQuadratic = 0.006;
    p.noiseSource =
        "σ = k·z² of structured light (Carfagni et al., IEEE Sensors J. 17(14), 2017); k = 0.006 /m calibrated in "
        "docs/simulator.md (0.5 mm at 0.3 m, 6 mm at 1 m)";
    p.worksInSunlight = false;
    all.push_back(p);
  }
  {
    CameraProfile p;
    p.name = "d415";
    p.description = "Intel RealSense D415 (active stereo, 848×480 depth, 55 mm baseline, 65° HFOV)";
    p.depth = pinhole(848, 480, 665.0, 0.001);
    p.minRange = 0.3;
    p.maxRange = 6.0;
    p.typicalRange = 1.0;
    p.noiseQuadratic = stereoQuadratic(665.0, 0.055);
    p.noiseSource =
        "σ = z²·0.08 px / (f·B), f = 665 px, B = 55 mm (Grunnet-Jepsen et al., Intel white paper "
        "'Tuning depth cameras for best performance', 2018): 2.2 mm at 1 m, 4.9 mm at 1.5 m";
    all.push_back(p);
  }
  {
    CameraProfile p;
    p.name = "d435";
    p.description = "Intel RealSense D435 / D435i (active stereo, 848×480 depth, 50 mm baseline, 87° HFOV)";
    p.depth = pinhole(848, 480, 427.0, 0.001);
    p.minRange = 0.2;
    p.maxRange = 6.0;
    p.typicalRange = 1.0;
    p.noiseQuadratic = stereoQuadratic(427.0, 0.050);
    p.noiseSource =
        "σ = z²·0.08 px / (f·B), f = 427 px, B = 50 mm (Grunnet-Jepsen et al., Intel white paper "
        "'Tuning depth cameras for best performance', 2018): 3.7 mm at 1 m, 8.4 mm at 1.5 m";
    all.push_back(p);
  }
  {
    CameraProfile p;
    p.name = "l515";
    p.description = "Intel RealSense L515 (MEMS lidar, 1024×768 depth, 70° HFOV; indoor)";
    p.technology = DepthTechnology::Lidar;
    p.depth = pinhole(1024, 768, 731.0, 0.00025);
    p.minRange = 0.25;
    p.maxRange = 9.0;
    p.typicalRange = 1.0;
    p.noiseConstant = 0.0005;
    p.noiseLinear = 0.0015;
    p.noiseQuadratic = 0.0;
    p.noiseSource =
        "Intel RealSense LiDAR Camera L515 datasheet (2020): depth precision about 2.5 mm (1σ) at 1 m, "
        "growing slowly with range; modelled as 0.5 mm + 1.5 mm/m·z";
    p.worksInSunlight = false;
    all.push_back(p);
  }
  {
    CameraProfile p;
    p.name = "azure-kinect-nfov";
    p.description = "Microsoft Azure Kinect, NFOV unbinned (time of flight, 640×576 depth, 75°×65°)";
    p.technology = DepthTechnology::TimeOfFlight;
    p.depth = pinhole(640, 576, 504.0, 0.001);
    p.minRange = 0.5;
    p.maxRange = 3.86;
    p.typicalRange = 1.4;
    p.noiseConstant = 0.0006;
    p.noiseLinear = 0.0014;
    p.noiseQuadratic = 0.0;
    p.noiseSource =
        "Microsoft, 'Azure Kinect DK hardware specifications' (random error σ ≤ 17 mm, systematic < 11 mm "
        "+ 0.1 % of z) and Tölgyessy et al., Sensors 21(2):413, 2021 (measured σ of a few mm at 1–3 m, "
        "NFOV); modelled as 0.6 mm + 1.4 mm/m·z: 2.0 mm at 1 m, 2.7 mm at 1.5 m";
    all.push_back(p);
  }
  {
    // What most Azure Kinect orchard recordings store: the NFOV depth transformed into the colour camera at 1080p
    // (k4a_transformation_depth_image_to_color_camera), one depth per colour pixel. Its depth is interpolated from
    // the 640×576 sensor, so neighbouring pixels' errors are not independent as the simulator draws them: a frame
    // of it is right in size and cost (about half a million points), optimistic in detail.
    CameraProfile p = all.back();  // the NFOV sensor's range and noise, on the colour camera's pixels
    p.name = "azure-kinect-1080p";
    p.description =
        "Microsoft Azure Kinect, NFOV depth registered to the 1920×1080 colour camera (time of flight, 90°×59°)";
    p.depth = pinhole(1920, 1080, 913.0, 0.001);
    p.noiseSource =
        "as azure-kinect-nfov (the depth is the NFOV sensor's, resampled); colour intrinsics of a typical factory "
        "calibration at 1080p (f ≈ 913 px)";
    all.push_back(p);
  }
  {
    CameraProfile p;
    p.name = "azure-kinect-wfov";
    p.description = "Microsoft Azure Kinect, WFOV 2×2 binned (time of flight, 512×512 depth, 120°×120°)";
    p.technology = DepthTechnology::TimeOfFlight;
    p.depth = pinhole(512, 512, 252.0, 0.001);
    p.minRange = 0.25;
    p.maxRange = 2.88;
    p.typicalRange = 1.2;
    p.noiseConstant = 0.001;
    p.noiseLinear = 0.002;
    p.noiseQuadratic = 0.0;
    p.noiseSource =
        "as azure-kinect-nfov, binned wide field of view (noisier per pixel, Tölgyessy et al. 2021); "
        "modelled as 1 mm + 2 mm/m·z: 3.0 mm at 1 m, 4.0 mm at 1.5 m. The lens is a fisheye: the profile "
        "is the pinhole of its central field";
    all.push_back(p);
  }
  {
    CameraProfile p;
    p.name = "generic";
    p.description = "A generic Kinect-class RGB-D camera (640×480 depth, 58° HFOV)";
    p.technology = DepthTechnology::StructuredLight;
    p.depth = pinhole(640, 480, 525.0, 0.001);
    p.minRange = 0.4;
    p.maxRange = 4.0;
    p.typicalRange = 1.0;
    p.noiseQuadratic = 0.0015;
    p.noiseSource =
        "Kinect v1 random error ≈ 1.5 mm at 1 m growing with z² (Khoshelham & Elberink, Sensors 12(2), "
        "2012)";
    all.push_back(p);
  }
  return all;
}

}  // namespace

const std::vector<CameraProfile>& cameraProfiles() {
  static const std::vector<CameraProfile> profiles = makeProfiles();
  return profiles;
}

std::vector<std::string> cameraProfileNames() {
  std::vector<std::string> names;
  for (const auto& p : cameraProfiles()) {
    names.push_back(p.name);
  }
  return names;
}

std::optional<CameraProfile> findCameraProfile(const std::string& name) {
  const auto& all = cameraProfiles();
  const auto it = std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.name == name; });
  return it == all.end() ? std::nullopt : std::optional<CameraProfile>(*it);
}

CameraProfile cameraProfile(const std::string& name, const std::string& origin) {
  if (auto p = findCameraProfile(name)) {
    return *p;
  }
  std::string known;
  for (const auto& n : cameraProfileNames()) {
    known += (known.empty() ? "" : ", ") + n;
  }
  throw InputError(origin, "unknown camera profile '" + name + "' (known: " + known + ")");
}

}  // namespace pomeseg::core
