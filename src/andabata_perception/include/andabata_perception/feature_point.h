#pragma once

// The point of the feature cloud (points/features): x, y, z, every candidate feature, the
// ground-truth label and the valid flag, registered with PCL so that pcl_conversions writes it.
#include <cstdint>

#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

namespace andabata_perception
{

// Candidate per-point features, computed from the covariance of a point and its k nearest
// neighbours (eigenvalues l1 >= l2 >= l3, eigenvectors e1, e2, e3 = normal) and from the
// heights of that neighbourhood in the levelled (gravity-aligned) frame.
enum Feature : int
{
  kScatterness = 0,     // l3 / l1: 1 for an isotropic blob
  kLinearness,          // (l1 - l2) / l1: 1 for a line
  kSurfaceness,         // (l2 - l3) / l1: 1 for a plane
  kNormalVerticality,   // |e3_z|: 1 for horizontal ground, 0 for a wall
  kLineVerticality,     // |e1_z|: 1 for a vertical scan line (wall, trunk), 0 for a ground line
  kHeightRange,         // max z - min z of the neighbourhood (m)
  kHeightAboveMin,      // z - min z of the neighbourhood (m)
  kRelativeHeight,      // (z - min z) / (max z - min z), 0 when the range is below 1 mm
  kHeightAboveSensor,   // mean z of the neighbourhood - z of the scan centre (m): tells a canopy
                        // overhead, locally as smooth as the ground, from the ground
  // Context of the wider surroundings (FeatureParams::context_radius, a horizontal grid), which
  // five neighbours cannot see: the base of a rock, a ditch floor, a steep slope.
  kContextHeightAboveMin,  // z - lowest z around (m)
  kContextHeightRange,     // highest z below the scan centre (or z) - lowest z around (m)
  kNumFeatures
};

// No PCL_ADD_POINT4D: the feature cloud is never searched, and without the 16-byte alignment
// a point takes 64 bytes instead of 80 on the wire. The union lets the core index the
// features by Feature while PCL sees one named field per feature.
struct FeaturePoint
{
  float x;
  float y;
  float z;
  union
  {
    float feature[kNumFeatures];  // indexed by Feature
    struct
    {
      float scatterness;
      float linearness;
      float surfaceness;
      float normal_verticality;
      float line_verticality;
      float height_range;
      float height_above_min;
      float relative_height;
      float height_above_sensor;
      float context_height_above_min;
      float context_height_range;
    };
  };
  std::uint32_t label;  // andabata_msgs/PointLabel of the input point (published only when the input has labels)
  std::uint8_t valid;   // 0 = indefinite: fewer than k neighbours within the search radius
};

}  // namespace andabata_perception

// Field names are those of the cloud and of the model (featureNames() returns them in Feature order).
POINT_CLOUD_REGISTER_POINT_STRUCT(andabata_perception::FeaturePoint,
                                  (float, x, x)(float, y, y)(float, z, z)
                                  (float, scatterness, scatterness)
                                  (float, linearness, linearness)
                                  (float, surfaceness, surfaceness)
                                  (float, normal_verticality, normal_verticality)
                                  (float, line_verticality, line_verticality)
                                  (float, height_range, height_range)
                                  (float, height_above_min, height_above_min)
                                  (float, relative_height, relative_height)
                                  (float, height_above_sensor, height_above_sensor)
                                  (float, context_height_above_min, context_height_above_min)
                                  (float, context_height_range, context_height_range)
                                  (std::uint32_t, label, label)
                                  (std::uint8_t, valid, valid))
