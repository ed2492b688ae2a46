#pragma once
// Stereo images of the simulated city with per-pixel ground truth.
//
// Each image is rasterised (rasterizer.h) on an undistorted pinhole canvas with the cameras'
// focal lengths, large enough that every pixel of the distorted image maps into it, and then
// warped to the distorted image with a precomputed map (bilinear for the picture, nearest for
// labels and depth): output pixel (u, v) takes the canvas point of the undistorted ray of
// (u, v). Faces are drawn front to back so the z-buffer rejects hidden pixels early.
// Sensor noise is Gaussian with sigma camera.noise_dn, taken from a fixed noise field at an
// offset drawn from (seed, frame, camera), so a frame's bytes do not depend on threading.
//
// Outputs per camera: the 8-bit image (grey, or BGR with camera.color), the 16-bit label image
// (traffic object id, 0 for the static scene and the sky) and, on request, the depth along the
// optical axis (CV_32F, m; 0 for the sky).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/camera_mount.h"
#include "sim/rasterizer.h"
#include "sim/scene.h"
#include "sim/texture_bank.h"
#include "sim/world.h"
#include "vision/camera_model.h"

namespace canyon::sim {

struct CameraImage {
  cv::Mat image;  ///< CV_8UC1 or CV_8UC3
  cv::Mat label;  ///< CV_16U
  cv::Mat depth;  ///< CV_32F, only when asked for
};

class StereoRenderer {
 public:
  /// Per-thread scratch memory; one per render thread.
  struct Workspace {
    Canvas canvas;
    std::vector<SceneQuad> objects;
    std::vector<RasterFace> faces;
    cv::Mat warped_depth;
  };

  /// Builds textures, scene and warp maps (about a second). `world` must outlive the renderer.
  explicit StereoRenderer(const World& world);

  /// Both cameras at scenario time t. Thread-safe given distinct workspaces.
  void render(double t, int64_t frame_index, std::array<CameraImage, 2>& out, Workspace& ws, bool depth = false) const;

  /// Extra static faces drawn with the city (calibration targets, test markers).
  void addStaticQuad(const SceneQuad& q) { scene_->addStatic(q); }
  const vision::CameraModel& model() const { return model_; }
  cv::Size canvasSize() const { return canvas_size_; }

 private:
  void renderCamera(int cam, const Eigen::Isometry3d& T_w_c, const std::vector<SceneQuad>& objects,
                    int64_t frame_index, CameraImage& out, Workspace& ws, bool depth) const;
  void collect(const std::vector<SceneQuad>& quads, const Eigen::Isometry3d& T_w_c, std::vector<RasterFace>& faces) const;

  const World& world_;
  std::unique_ptr<TextureBank> textures_;
  std::unique_ptr<Scene> scene_;
  vision::CameraModel model_;  ///< cam0 from calib.yaml (cam1 has the same intrinsics)
  Eigen::Isometry3d T_b_c_[2];
  cv::Size canvas_size_;
  double ccx_ = 0, ccy_ = 0;  // canvas principal point
  cv::Mat map_fixed_, map_frac_, map_nearest_;
  std::vector<int> row_lo_, row_hi_;  // canvas columns the warp reads, per row
  cv::Mat sky_;
  cv::Mat noise_;  // CV_16S field, 1024 x 1024
  bool color_ = false;
};

}  // namespace canyon::sim
