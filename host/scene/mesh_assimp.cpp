// The mesh reader module (raytrace-mesh.so, see mesh_module.h): the only code
// that links the Open Asset Import Library. It reads STL, .gltf and .glb
// into triangles with the file's node transforms applied, and opens no file
// itself: assimp's every open goes through MeshFileSystem to the host.
#include <cmath>
#include <deque>
#include <memory>

#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "mesh_module.h"

namespace rt {
namespace {

// assimp's file system: the main file from the bytes the host read, any
// other (a glTF's .bin buffers) through the host's readFile. The first
// refusal is kept, because assimp's own message for a failed open says less.
class MeshFileSystem final : public Assimp::IOSystem {
public:
    explicit MeshFileSystem(const MeshReadRequest& request) : request_(request) {}

    bool Exists(const char* file) const override { return isMain(file) || part(file) != nullptr; }
    char getOsSeparator() const override { return '/'; }

    Assimp::IOStream* Open(const char* file, const char* mode) override {
        if (mode == nullptr || mode[0] != 'r') return nullptr;  // a reader never writes
        const std::string* bytes = isMain(file) ? &request_.bytes : part(file);
        if (bytes == nullptr) return nullptr;
        return new Assimp::MemoryIOStream(reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size(), false);
    }
    void Close(Assimp::IOStream* stream) override { delete stream; }

    const std::string& firstError() const { return error_; }

private:
    bool isMain(const char* file) const { return request_.path == file; }

    // Each part is read once; assimp may ask whether it exists, then open it.
    const std::string* part(const char* file) const {
        for (const auto& [path, bytes] : parts_)
            if (path == file) return &bytes;
        std::string bytes, error;
        if (!request_.readFile(request_.readContext, file, bytes, error)) {
            if (error_.empty()) error_ = error;
            return nullptr;
        }
        return &parts_.emplace_back(file, std::move(bytes)).second;
    }

    const MeshReadRequest& request_;
    mutable std::deque<std::pair<std::string, std::string>> parts_;
    mutable std::string error_;
};

struct Walk {
    const aiScene& scene;
    MeshReadResult& result;
    std::string& error;
    unsigned fileMaterials = 0;  // assimp's materials [0, this) are the file's own
};

// What assimp 5.2's glTF 2.0 importer keeps of a material: the
// metallic-roughness factors and the transmission and ior extensions (it
// leaves a key out where the file does, so the glTF defaults stay).
FileMaterialParameters materialParameters(const aiMaterial& material) {
    FileMaterialParameters p;
    p.name = material.GetName().C_Str();
    aiColor4D base;
    if (material.Get(AI_MATKEY_BASE_COLOR, base) == aiReturn_SUCCESS) {
        p.baseColor[0] = base.r, p.baseColor[1] = base.g, p.baseColor[2] = base.b, p.baseColor[3] = base.a;
    }
    material.Get(AI_MATKEY_METALLIC_FACTOR, p.metallic);
    material.Get(AI_MATKEY_ROUGHNESS_FACTOR, p.roughness);
    material.Get(AI_MATKEY_TRANSMISSION_FACTOR, p.transmission);
    material.Get(AI_MATKEY_REFRACTI, p.ior);
    for (aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE, aiTextureType_METALNESS,
                               aiTextureType_DIFFUSE_ROUGHNESS, aiTextureType_NORMALS, aiTextureType_EMISSIVE,
                               aiTextureType_LIGHTMAP, aiTextureType_UNKNOWN})
        p.textured |= material.GetTextureCount(type) > 0;
    return p;
}

glm::vec3 transformPoint(const aiMatrix4x4& m, const aiVector3D& v) {
    const aiVector3D p = m * v;
    return {p.x, p.y, p.z};
}

glm::vec3 transformNormal(const aiMatrix3x3& m, const aiVector3D& v) {
    const aiVector3D n = m * v;
    return {n.x, n.y, n.z};
}

std::string meshName(const aiMesh& mesh, unsigned index) {
    return mesh.mName.length ? "mesh \"" + std::string(mesh.mName.C_Str()) + "\"" : "mesh " + std::to_string(index);
}

// Appends one mesh's triangles, placed by `toFile`; false on a face that
// names a vertex the mesh does not have.
bool appendMesh(Walk& walk, unsigned index, const aiMatrix4x4& toFile) {
    const aiMesh& mesh = *walk.scene.mMeshes[index];
    aiMatrix3x3 normalToFile(toFile);
    normalToFile.Inverse().Transpose();
    MeshReadResult& out = walk.result;
    const bool normals = mesh.HasNormals();
    const int32_t materialId = mesh.mMaterialIndex < walk.fileMaterials ? int32_t(mesh.mMaterialIndex) : -1;
    if (!normals && out.meshWithoutNormals.empty()) out.meshWithoutNormals = meshName(mesh, index);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) {  // points and lines; polygons were triangulated
            ++out.skippedPrimitives;
            continue;
        }
        for (unsigned k = 0; k < 3; ++k) {
            const unsigned v = face.mIndices[k];
            if (v >= mesh.mNumVertices) {
                walk.error = meshName(mesh, index) + ": face " + std::to_string(f + 1) + " refers to vertex " +
                             std::to_string(v) + ", which does not exist (" + std::to_string(mesh.mNumVertices) +
                             " vertices)";
                return false;
            }
            out.positions.push_back(transformPoint(toFile, mesh.mVertices[v]));
            if (normals) out.normals.push_back(transformNormal(normalToFile, mesh.mNormals[v]));
        }
        out.triangleMaterial.push_back(materialId);
    }
    return true;
}

// Depth first, each node's transform composed onto its parent's (glTF 2.0
// §3.5.3: a node's global transform is its parents' times its own).
bool walkNode(Walk& walk, const aiNode& node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 toFile = parent * node.mTransformation;
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
        if (node.mMeshes[i] >= walk.scene.mNumMeshes) {
            walk.error = "node \"" + std::string(node.mName.C_Str()) + "\" names a mesh that does not exist";
            return false;
        }
        if (!appendMesh(walk, node.mMeshes[i], toFile)) return false;
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
        if (!walkNode(walk, *node.mChildren[c], toFile)) return false;
    return true;
}

bool readMesh(const MeshReadRequest& request, MeshReadResult& result, std::string& error) {
    Assimp::Importer importer;
    auto* files = new MeshFileSystem(request);
    importer.SetIOHandler(files);  // the importer owns it from here
    // Triangulate splits polygons; nothing else: the host transforms, checks
    // and packs the triangles, and no step here may invent normals the file
    // does not have ("smooth" uses the file's own).
    const aiScene* scene = importer.ReadFile(request.path, aiProcess_Triangulate);
    if (scene == nullptr || scene->mRootNode == nullptr) {
        error = files->firstError().empty() ? std::string(importer.GetErrorString()) : files->firstError();
        if (error.empty()) error = "the file holds no scene";
        return false;
    }
    result.cameras = scene->mNumCameras;
    result.lights = scene->mNumLights;
    std::size_t corners = 0;  // each mesh placed once, as PLY, STL and most glTF files do
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) corners += 3 * std::size_t(scene->mMeshes[i]->mNumFaces);
    result.positions.reserve(corners);
    result.normals.reserve(corners);
    result.triangleMaterial.reserve(corners / 3);
    Walk walk{*scene, result, error, 0};
    // assimp 5.2's glTF 2.0 importer appends one default material after the
    // file's, for primitives that name none; the other formats have none of
    // their own (STL).
    const bool gltf = request.format == MeshFormat::Gltf || request.format == MeshFormat::Glb;
    walk.fileMaterials = gltf && scene->mNumMaterials > 0 ? scene->mNumMaterials - 1 : 0;
    for (unsigned i = 0; i < walk.fileMaterials; ++i) result.materials.push_back(materialParameters(*scene->mMaterials[i]));
    if (!walkNode(walk, *scene->mRootNode, aiMatrix4x4())) return false;
    if (!result.meshWithoutNormals.empty()) result.normals.clear();
    return true;
}

}  // namespace
}  // namespace rt

// The entry point has the one type openModule calls (module_file.h): a call through another
// function type is undefined (UBSan: -fsanitize=function).
extern "C" __attribute__((visibility("default"))) const void* raytrace_mesh_module() {
    static const rt::MeshModuleApi api{rt::kMeshModuleVersion, rt::readMesh};
    return &api;
}
