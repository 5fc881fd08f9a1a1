// The features on the committed simulator scan (data/fixture_scan.npz, exported to float32 by
// CMake as FIXTURE_XYZ): equal to the implementation before the port to PCL, whose forest is
// committed, and the same neighbourhoods with every search backend.
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "andabata_perception/point_features.h"

using namespace andabata_perception;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
struct Fixture
{
  Cloud::Ptr cloud{ new Cloud };
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
};

// FIXTURE_XYZ: x, y, z float32 triples; FIXTURE_XYZ ".centre": the scan centre, 3 float32.
const Fixture& fixture()
{
  static const Fixture f = [] {
    Fixture out;
    std::ifstream xyz(FIXTURE_XYZ, std::ios::binary);
    float p[3];
    while (xyz.read(reinterpret_cast<char*>(p), sizeof(p)))
      out.cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    std::ifstream centre(std::string(FIXTURE_XYZ) + ".centre", std::ios::binary);
    centre.read(reinterpret_cast<char*>(out.centre.data()), 3 * sizeof(float));
    return out;
  }();
  return f;
}

struct Reference
{
  int index;  // input index
  float feature[kHeightAboveSensor + 1];  // the features of before the port (the context ones came later)
  int valid;
};

// Written by the implementation before the port (nanoflann + Eigen's computeDirect, commit
// 97cb82f) on this fixture: points spread over the cloud, the extremes of every feature, and
// indefinite points.
const Reference kReference[] = {
  { 0, { 0.0556983352f, 0.925786853f, 0.018514799f, 0.792729378f, 0.590046227f, 0.0224817879f, 0.0110705337f, 0.492422312f, -0.72492677f }, 1 },
  { 3, { 0.0390201323f, 0.659567177f, 0.301412702f, 0.190180168f, 0.0747854635f, 0.0162153989f, 0.0f, 0.0f, -0.729448676f }, 1 },
  { 4, { 0.0522499196f, 0.83590579f, 0.111844286f, 0.471656442f, 0.155969217f, 0.0132882968f, 0.0132882968f, 1.0f, -0.721086144f }, 1 },
  { 161, { 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f }, 0 },
  { 1207, { 0.000699920987f, 0.692556918f, 0.306743175f, 0.99999994f, 0.000245038769f, 0.00699869543f, 0.000171083957f, 0.0244451202f, -0.730327964f }, 1 },
  { 2070, { 0.15496929f, 0.590389371f, 0.254641324f, 0.834751904f, 0.404369533f, 0.0161694568f, 0.01403361f, 0.867908537f, -0.718208253f }, 1 },
  { 4142, { 0.0573314056f, 0.68637985f, 0.256288737f, 0.970081031f, 0.0298886299f, 0.0166182369f, 0.000956597738f, 0.0575631261f, -0.734654903f }, 1 },
  { 6190, { 0.148579657f, 0.493591219f, 0.357829124f, 0.0989188924f, 0.459394068f, 0.202242851f, 0.133159161f, 0.658412218f, 4.43208408f }, 1 },
  { 7887, { 6.89964443e-14f, 0.976439893f, 0.0235601217f, 0.00779287284f, 0.997872293f, 0.213493228f, 0.0853096843f, 0.399589658f, -0.0449092872f }, 1 },
  { 8256, { 0.0318903215f, 0.723133683f, 0.244975969f, 0.534601808f, 0.21839501f, 0.0107922051f, 0.00258160383f, 0.239210039f, -0.716982365f }, 1 },
  { 9471, { 0.049903743f, 0.543170929f, 0.406925321f, 0.658351421f, 7.58086244e-05f, 0.263255119f, 0.263255119f, 1.0f, 6.13957167f }, 1 },
  { 10307, { 0.136454627f, 0.242466971f, 0.621078432f, 0.0854269862f, 0.879819334f, 0.848775387f, 0.488849163f, 0.57594645f, 4.2363081f }, 1 },
  { 10311, { 0.306232631f, 0.49864313f, 0.195124239f, 0.54774493f, 0.829619169f, 0.385509014f, 0.115772724f, 0.300311327f, 4.25052547f }, 1 },
  { 12383, { 0.00133674557f, 0.223564625f, 0.775098622f, 0.999950707f, 0.00979144219f, 0.00750042871f, 0.00750042871f, 1.0f, -0.69060725f }, 1 },
  { 13282, { 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f }, 0 },
  { 14469, { 0.270056993f, 0.433695108f, 0.2962479f, 0.847152233f, 0.173693463f, 0.0161410756f, 0.00777279027f, 0.481553406f, -0.737304628f }, 1 },
  { 16017, { 2.90085404e-06f, 0.65874809f, 0.341248989f, 0.999998569f, 0.000526801916f, 0.000894874334f, 0.000333018601f, 0.0f, -0.688821435f }, 1 },
  { 16549, { 2.47887377e-10f, 0.576090515f, 0.423909456f, 0.00282590231f, 0.999991596f, 0.0292829126f, 0.0129355453f, 0.441743821f, -0.717840612f }, 1 },
  { 16550, { 3.85346949e-10f, 0.59517473f, 0.40482524f, 0.00282174069f, 0.797010183f, 0.024973426f, 0.0128700323f, 0.51534909f, -0.713676393f }, 1 },
  { 18603, { 0.00303238514f, 0.634731054f, 0.362236559f, 0.995826185f, 0.0317517258f, 0.00309521332f, 0.000610012561f, 0.197082564f, -0.713147283f }, 1 },
  { 20611, { 9.26519209e-11f, 0.66305089f, 0.33694911f, 1.13980259e-05f, 0.329019248f, 0.017990062f, 0.00850028917f, 0.472499162f, -0.72118336f }, 1 },
  { 20684, { 0.0382761583f, 0.482880026f, 0.478843808f, 0.972036779f, 0.230195135f, 0.015155796f, 0.0144752525f, 0.955096841f, -0.709114194f }, 1 },
  { 22780, { 2.68769418e-05f, 0.323341817f, 0.676631272f, 0.999443471f, 0.0272772405f, 0.0101572275f, 0.00408220291f, 0.401901305f, -0.838530242f }, 1 },
  { 23752, { 5.40151916e-07f, 0.99978137f, 0.000218097208f, 0.992832065f, 0.0102712801f, 0.00818064436f, 0.00397546962f, 0.485960454f, -0.712963939f }, 1 },
  { 24862, { 0.170236632f, 0.549032867f, 0.280730486f, 0.237883165f, 0.039774172f, 0.0286647994f, 0.0208745375f, 0.728228986f, -0.741529346f }, 1 },
  { 26076, { 5.77403398e-06f, 0.998778462f, 0.00121575233f, 0.995042264f, 0.0251065809f, 0.0200165659f, 0.00880089402f, 0.439680517f, -0.994418561f }, 1 },
  { 26396, { 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f }, 0 },
  { 26935, { 0.134663582f, 0.459293902f, 0.406042516f, 0.0620368309f, 0.765922725f, 0.0269015487f, 0.00966300257f, 0.359198749f, -0.717628837f }, 1 },
  { 28988, { 0.0568192899f, 0.575273454f, 0.367907226f, 0.982219398f, 0.130306467f, 0.0124481134f, 0.00246161968f, 0.197750419f, -0.708752155f }, 1 },
  { 29884, { 0.772945762f, 0.103109874f, 0.123944372f, 0.0561989546f, 0.7370103f, 0.0333266445f, 0.0333266445f, 1.0f, -0.732427776f }, 1 },
  { 31020, { 0.0176927801f, 0.902365327f, 0.0799418837f, 0.168062404f, 0.123357691f, 0.0108448993f, 8.77734274e-05f, 0.00809352193f, -0.721145689f }, 1 },
  { 33055, { 0.272878557f, 0.228831828f, 0.498289615f, 0.918224812f, 0.332924038f, 0.0191970617f, 0.00520761032f, 0.271271199f, -0.728716075f }, 1 },
  { 35088, { 4.41093819e-12f, 0.922331691f, 0.0776682943f, 0.0104962876f, 0.267037272f, 0.0182732921f, 0.0135246478f, 0.740131974f, -0.734101415f }, 1 },
  { 36082, { 0.00237598456f, 0.559637666f, 0.437986374f, 0.999743044f, 2.91565868e-07f, 0.00851743482f, 0.00764542958f, 0.897621155f, -0.758256316f }, 1 },
  { 37124, { 0.00037333573f, 0.417136878f, 0.582489789f, 0.999635696f, 0.021121921f, 0.0088106934f, 0.00557028688f, 0.632218897f, -0.773881853f }, 1 },
  { 39151, { 0.00617066212f, 0.16522342f, 0.82860589f, 0.995931804f, 0.0325504318f, 0.00976959243f, 0.0013948977f, 0.142779514f, -0.711488426f }, 1 },
  { 41188, { 0.121849939f, 0.671165287f, 0.206984773f, 0.717226684f, 0.195462033f, 0.0122626461f, 0.0f, 0.0f, -0.720774531f }, 1 },
  { 43227, { 0.015530522f, 0.425893784f, 0.55857569f, 0.978291631f, 0.187567323f, 0.0135505926f, 0.0135090165f, 0.996931791f, -0.725148141f }, 1 },
  { 45285, { 0.0157235451f, 0.829797149f, 0.154479325f, 0.485505402f, 0.0460596085f, 0.0216248408f, 0.0162442736f, 0.751185834f, -0.720039845f }, 1 },
  { 46889, { 2.78963398e-05f, 0.0042185504f, 0.995753527f, 0.999333799f, 0.0357699133f, 0.0191898942f, 0.00658856332f, 0.343335062f, -0.620267987f }, 1 },
  { 47222, { 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f }, 0 },
  { 47373, { 0.0502101146f, 0.58520788f, 0.364582002f, 0.134495184f, 0.0630750507f, 0.0113833677f, 0.00946796127f, 0.831736386f, -0.71295011f }, 1 },
};
}  // namespace

TEST(FixtureFeatures, EqualToThePrePortImplementation)
{
  const auto& f = fixture();
  ASSERT_EQ(f.cloud->size(), 47374u) << "fixture not found or changed: " << FIXTURE_XYZ;
  FeatureParams params;  // 5 neighbours within 0.5 m, 12 m: config/perception.yaml
  params.threads = 2;
  const auto r = computeFeatures(f.cloud, f.centre, params);
  ASSERT_EQ(r.index.size(), 46875u);  // as before the port
  int valid = 0;
  for (const auto& p : r.points)
    valid += p.valid;
  EXPECT_EQ(valid, 46145);
  for (const auto& ref : kReference)
  {
    const auto it = std::lower_bound(r.index.begin(), r.index.end(), ref.index);
    ASSERT_TRUE(it != r.index.end() && *it == ref.index) << "point " << ref.index;
    const auto& p = r.points[it - r.index.begin()];
    EXPECT_EQ(p.valid, ref.valid) << "point " << ref.index;
    for (int k = 0; k <= kHeightAboveSensor; ++k)
      EXPECT_NEAR(p.feature[k], ref.feature[k], 1e-5) << featureNames()[k] << " of point " << ref.index;
    EXPECT_EQ(p.x, (*f.cloud)[ref.index].x);
  }
  // Only the three configured features (the normal without the other eigenvectors): the same.
  const Feature chosen[] = { kNormalVerticality, kHeightRange, kHeightAboveSensor };
  params.wanted = 0;
  for (const auto c : chosen)
    params.wanted |= 1u << c;
  const auto three = computeFeatures(f.cloud, f.centre, params);
  ASSERT_EQ(three.index, r.index);
  for (size_t j = 0; j < r.index.size(); ++j)
  {
    ASSERT_EQ(three.points[j].valid, r.points[j].valid);
    for (const auto c : chosen)
      ASSERT_NEAR(three.points[j].feature[c], r.points[j].feature[c], 1e-6) << featureNames()[c] << " of point " << j;
  }
}

TEST(FixtureFeatures, EveryBackendFindsTheSameNeighbourhoods)
{
  const auto& f = fixture();
  ASSERT_FALSE(f.cloud->empty()) << FIXTURE_XYZ;
  pcl::IndicesPtr all(new pcl::Indices(f.cloud->size()));
  for (size_t i = 0; i < all->size(); ++i)
    (*all)[i] = static_cast<pcl::index_t>(i);
  const int k = 6;  // 5 neighbours and the point itself
  const double radius = 0.5;
  NeighbourSearch reference(SearchBackend::kNanoflann, 0.1);
  reference.setInputCloud(f.cloud, all);
  for (const auto backend : { SearchBackend::kKdTree, SearchBackend::kOctree })
  {
    NeighbourSearch search(backend, 0.1);
    search.setInputCloud(f.cloud, all);
    int same = 0, tied = 0;
    for (size_t q = 0; q < f.cloud->size(); q += 2)  // every other point: the octree is slow
    {
      pcl::Indices a, b;
      std::vector<float> da, db;
      reference.nearestWithin((*f.cloud)[q], k, radius, a, da);
      search.nearestWithin((*f.cloud)[q], k, radius, b, db);
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (a == b)
      {
        ++same;
        continue;
      }
      // Another point at exactly the k-th distance may be picked; nothing else may differ.
      std::sort(da.begin(), da.end());
      std::sort(db.begin(), db.end());
      ASSERT_EQ(da.size(), db.size()) << searchBackendName(backend) << " point " << q;
      for (size_t i = 0; i < da.size(); ++i)
        ASSERT_NEAR(da[i], db[i], 1e-6) << searchBackendName(backend) << " point " << q;
      ++tied;
    }
    EXPECT_LT(tied, same / 1000) << searchBackendName(backend);
  }
  // And the same features: the backends differ only in the order of the neighbours (the last bits).
  FeatureParams params;
  params.threads = 2;
  params.search_backend = SearchBackend::kNanoflann;
  const auto expected = computeFeatures(f.cloud, f.centre, params);
  for (const auto backend : { SearchBackend::kKdTree, SearchBackend::kOctree })
  {
    params.search_backend = backend;
    const auto r = computeFeatures(f.cloud, f.centre, params);
    ASSERT_EQ(r.index, expected.index) << searchBackendName(backend);
    for (size_t j = 0; j < r.index.size(); ++j)
    {
      ASSERT_EQ(r.points[j].valid, expected.points[j].valid) << searchBackendName(backend) << " point " << j;
      for (int k = 0; k < kNumFeatures; ++k)
        ASSERT_NEAR(r.points[j].feature[k], expected.points[j].feature[k], 1e-6)
            << searchBackendName(backend) << " " << featureNames()[k] << " of point " << r.index[j];
    }
  }
}
