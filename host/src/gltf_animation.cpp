// glTF 2.0 skinned animations: assimp reads the file (nodes, skin, animation keys); skinning and key interpolation
// are ours (gltf_animation.hpp), in double precision.
#include "gltf_animation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace usph::host {

namespace {

Eigen::Affine3d to_affine(const aiMatrix4x4& m) {
  Eigen::Matrix4d a;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = double(m[r][c]);
  return Eigen::Affine3d(a);
}

// One node's animated translation, rotation and scale keys (times in s).
struct Track {
  std::vector<double> tp, tr, ts;
  std::vector<Eigen::Vector3d> p, s;
  std::vector<Eigen::Quaterniond> r;
};

// The key interval [k, k+1] holding t and the fraction along it (clamped at the ends).
std::pair<size_t, double> bracket(const std::vector<double>& times, double t) {
  if (times.size() == 1 || t <= times.front()) return {0, 0.0};
  if (t >= times.back()) return {times.size() - 1, 0.0};
  const size_t k = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  return {k, (t - times[k]) / (times[k + 1] - times[k])};
}

template <class T>
T lerp_keys(const std::vector<double>& times, const std::vector<T>& v, double t) {
  const auto [k, f] = bracket(times, t);
  return f == 0.0 ? v[k] : T((1.0 - f) * v[k] + f * v[k + 1]);
}

Eigen::Quaterniond slerp_keys(const std::vector<double>& times, const std::vector<Eigen::Quaterniond>& q, double t) {
  const auto [k, f] = bracket(times, t);
  return f == 0.0 ? q[k] : q[k].slerp(f, q[k + 1]);
}

std::string names_of(const aiScene* s) {
  std::string out;
  for (unsigned a = 0; a < s->mNumAnimations; ++a)
    out += (a ? ", " : "") + std::string("'") + s->mAnimations[a]->mName.C_Str() + "'";
  return out.empty() ? "none" : out;
}

// A node of the file's hierarchy: its parent (-1: the root), rest transform and animation track (-1: none).
struct SkinNode {
  int parent;
  Eigen::Affine3d rest;
  int track = -1;
};

}  // namespace

struct SkinnedMesh::Data {
  std::vector<SkinNode> nodes;  // parents before children
  std::vector<Track> tracks;
  std::vector<int> joint_node;
  std::vector<Eigen::Affine3d> inverse_bind;
  std::vector<Eigen::Vector3d> vertices;  // bind space
  std::vector<std::array<int, 4>> vertex_joints;
  std::vector<std::array<double, 4>> vertex_weights;
};

namespace {

void add_nodes(const aiNode* n, int parent, std::vector<SkinNode>& out, std::map<std::string, int>& index) {
  const int me = int(out.size());
  out.push_back({parent, to_affine(n->mTransformation), -1});
  index.emplace(n->mName.C_Str(), me);
  for (unsigned c = 0; c < n->mNumChildren; ++c) add_nodes(n->mChildren[c], me, out, index);
}

// Keeps the 4 largest (joint, weight) pairs, renormalised to sum 1.
void keep_four(std::vector<std::pair<double, int>>& w, std::array<int, 4>& joints, std::array<double, 4>& weights) {
  std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double sum = 0.0;
  for (size_t k = 0; k < 4; ++k) {
    joints[k] = k < w.size() ? w[k].second : 0;
    weights[k] = k < w.size() ? w[k].first : 0.0;
    sum += weights[k];
  }
  for (double& x : weights) x = sum > 0.0 ? x / sum : 0.0;
}

}  // namespace

SkinnedMesh::SkinnedMesh(const std::filesystem::path& file, const std::string& animation)
    : data_(std::make_unique<Data>()), animation_(animation) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw GltfError("mesh file '" + file.string() + "' does not exist (a path relative to the scene file)");
  const std::string ext = file.extension().string();
  if (ext != ".gltf" && ext != ".glb")
    throw GltfError("mesh file '" + file.string() + "' is not a glTF 2.0 file (expected a .gltf or .glb file)");
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(file.string(), aiProcess_Triangulate);
  if (!s || !s->mRootNode)
    throw GltfError("mesh file '" + file.string() + "' could not be read as glTF 2.0 (assimp: " +
                    importer.GetErrorString() + ")");
  Data& d = *data_;
  std::map<std::string, int> node_index;
  add_nodes(s->mRootNode, -1, d.nodes, node_index);

  const aiAnimation* anim = nullptr;
  for (unsigned a = 0; a < s->mNumAnimations; ++a)
    if (animation == s->mAnimations[a]->mName.C_Str()) anim = s->mAnimations[a];
  if (!anim)
    throw GltfError("mesh file '" + file.string() + "' has no animation '" + animation + "' (its animations: " +
                    names_of(s) + ")");
  const double tps = anim->mTicksPerSecond > 0.0 ? anim->mTicksPerSecond : 1.0;
  duration_ = anim->mDuration / tps;
  for (unsigned c = 0; c < anim->mNumChannels; ++c) {
    const aiNodeAnim* ch = anim->mChannels[c];
    const auto it = node_index.find(ch->mNodeName.C_Str());
    if (it == node_index.end()) continue;
    Track tr;
    for (unsigned k = 0; k < ch->mNumPositionKeys; ++k) {
      const aiVectorKey& key = ch->mPositionKeys[k];
      tr.tp.push_back(key.mTime / tps), tr.p.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
    }
    for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) {
      const aiQuatKey& key = ch->mRotationKeys[k];
      tr.tr.push_back(key.mTime / tps), tr.r.emplace_back(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
    }
    for (unsigned k = 0; k < ch->mNumScalingKeys; ++k) {
      const aiVectorKey& key = ch->mScalingKeys[k];
      tr.ts.push_back(key.mTime / tps), tr.s.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
    }
    d.nodes[size_t(it->second)].track = int(d.tracks.size());
    d.tracks.push_back(std::move(tr));
  }

  // Every skinned mesh of the file, its bones as joints (one joint per distinct node).
  std::map<int, int> joint_of_node;
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    const aiMesh* mesh = s->mMeshes[m];
    if (!mesh->HasBones()) continue;
    const int base = int(d.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      d.vertices.emplace_back(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z);
    std::vector<std::vector<std::pair<double, int>>> w(mesh->mNumVertices);
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      const aiBone* bone = mesh->mBones[b];
      const auto it = node_index.find(bone->mName.C_Str());
      if (it == node_index.end())
        throw GltfError("mesh file '" + file.string() + "': joint '" + bone->mName.C_Str() + "' is not a node of the file");
      auto [jt, fresh] = joint_of_node.emplace(it->second, int(d.joint_node.size()));
      if (fresh) d.joint_node.push_back(it->second), d.inverse_bind.push_back(to_affine(bone->mOffsetMatrix));
      for (unsigned k = 0; k < bone->mNumWeights; ++k) {
        const unsigned v = bone->mWeights[k].mVertexId;
        if (v >= mesh->mNumVertices)
          throw GltfError("mesh file '" + file.string() + "': joint '" + bone->mName.C_Str() + "' weights vertex " +
                          std::to_string(v) + " of a mesh of " + std::to_string(mesh->mNumVertices));
        w[v].emplace_back(double(bone->mWeights[k].mWeight), jt->second);
      }
    }
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      std::array<int, 4> j;
      std::array<double, 4> x;
      keep_four(w[v], j, x);
      d.vertex_joints.push_back(j), d.vertex_weights.push_back(x);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 3)
        triangles_.push_back({base + int(mesh->mFaces[f].mIndices[0]), base + int(mesh->mFaces[f].mIndices[1]),
                              base + int(mesh->mFaces[f].mIndices[2])});
  }
  if (triangles_.empty())
    throw GltfError("mesh file '" + file.string() + "' has no skinned triangle mesh (expected a mesh with a skin)");
  for (const auto& x : d.vertex_weights)
    if (x[0] + x[1] + x[2] + x[3] < 0.5)
      throw GltfError("mesh file '" + file.string() + "' has vertices no joint moves (every vertex needs skin weights)");
}

SkinnedMesh::~SkinnedMesh() = default;

std::vector<std::array<double, 12>> SkinnedMesh::joint_matrices(double t) const {
  const Data& d = *data_;
  const double tc = duration_ > 0.0 ? t - duration_ * std::floor(t / duration_) : 0.0;
  std::vector<Eigen::Affine3d> global(d.nodes.size());
  for (size_t n = 0; n < d.nodes.size(); ++n) {
    Eigen::Affine3d local = d.nodes[n].rest;
    if (d.nodes[n].track >= 0) {
      const Track& tr = d.tracks[size_t(d.nodes[n].track)];
      Eigen::Vector3d p, s;
      Eigen::Matrix3d r, scale;
      local.computeRotationScaling(&r, &scale);
      p = local.translation(), s = scale.diagonal();
      Eigen::Quaterniond q(r);
      if (!tr.tp.empty()) p = lerp_keys(tr.tp, tr.p, tc);
      if (!tr.tr.empty()) q = slerp_keys(tr.tr, tr.r, tc).normalized();
      if (!tr.ts.empty()) s = lerp_keys(tr.ts, tr.s, tc);
      local = Eigen::Translation3d(p) * q * Eigen::Scaling(s);
    }
    global[n] = d.nodes[n].parent < 0 ? local : global[size_t(d.nodes[n].parent)] * local;
  }
  std::vector<std::array<double, 12>> out(d.joint_node.size());
  for (size_t j = 0; j < out.size(); ++j) {
    const Eigen::Affine3d m = global[size_t(d.joint_node[j])] * d.inverse_bind[j];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out[j][size_t(4 * r + c)] = m.matrix()(r, c);
  }
  return out;
}

namespace {

// sum_k w_k M_{j_k} (a 3x4 blend of joint matrices).
std::array<double, 12> blend(const std::vector<std::array<double, 12>>& m, const std::array<int, 4>& j,
                             const std::array<double, 4>& w) {
  std::array<double, 12> a{};
  for (size_t k = 0; k < 4; ++k)
    if (w[k] != 0.0)
      for (size_t e = 0; e < 12; ++e) a[e] += w[k] * m[size_t(j[k])][e];
  return a;
}

Point3 transform_point(const std::array<double, 12>& a, const Point3& x) {
  Point3 y;
  for (size_t r = 0; r < 3; ++r) y[r] = a[4 * r] * x[0] + a[4 * r + 1] * x[1] + a[4 * r + 2] * x[2] + a[4 * r + 3];
  return y;
}

}  // namespace

std::vector<std::array<Point3, 3>> SkinnedMesh::pose(double t) const {
  const Data& d = *data_;
  const auto m = joint_matrices(t);
  std::vector<Point3> v(d.vertices.size());
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = transform_point(blend(m, d.vertex_joints[i], d.vertex_weights[i]), {d.vertices[i].x(), d.vertices[i].y(), d.vertices[i].z()});
  std::vector<std::array<Point3, 3>> tris(triangles_.size());
  for (size_t f = 0; f < tris.size(); ++f)
    for (size_t c = 0; c < 3; ++c) tris[f][c] = v[size_t(triangles_[f][c])];
  return tris;
}

std::vector<std::array<Point3, 3>> SkinnedMesh::rest_pose() const {
  const Data& d = *data_;
  std::vector<std::array<Point3, 3>> tris(triangles_.size());
  for (size_t f = 0; f < tris.size(); ++f)
    for (size_t c = 0; c < 3; ++c) {
      const Eigen::Vector3d& v = d.vertices[size_t(triangles_[f][c])];
      tris[f][c] = {v.x(), v.y(), v.z()};
    }
  return tris;
}

SkinBinding SkinnedMesh::bind_rest(const std::vector<Point3>& points) const {
  const Data& d = *data_;
  const auto tris = rest_pose();
  SkinBinding b;
  for (const Point3& x0 : points) {
    // The skin weights at the surface point nearest to x0 that x0 lies behind (barycentric blend of its triangle's
    // corners). Nearest vertices instead would favour finely tessellated parts (a leg) over the large triangles of
    // the body.
    std::array<double, 3> bary{};
    const size_t f = closest_triangle(tris, x0, bary, true);
    std::map<int, double> acc;
    for (size_t c = 0; c < 3; ++c) {
      const size_t v = size_t(triangles_[f][c]);
      for (size_t q = 0; q < 4; ++q)
        if (d.vertex_weights[v][q] != 0.0) acc[d.vertex_joints[v][q]] += bary[c] * d.vertex_weights[v][q];
    }
    std::vector<std::pair<double, int>> wp;
    for (const auto& [j, x] : acc) wp.emplace_back(x, j);
    std::array<int, 4> joints;
    std::array<double, 4> weights;
    keep_four(wp, joints, weights);
    b.joints.push_back(joints), b.weights.push_back(weights), b.bind.push_back(x0);
  }
  return b;
}

void SkinnedMesh::move(const SkinBinding& binding, double t, std::vector<Point3>& out) const {
  const auto m = joint_matrices(t);
  out.resize(binding.bind.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = transform_point(blend(m, binding.joints[i], binding.weights[i]), binding.bind[i]);
}

}  // namespace usph::host
