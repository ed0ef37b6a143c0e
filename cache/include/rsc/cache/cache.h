#pragma once
// Everything of rsc::cache: the container format, fingerprints, writer, reader.
#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_reader.h"
#include "rsc/cache/cache_writer.h"
#include "rsc/cache/fingerprint.h"
#include "rsc/cache/format.h"

// Typical use (the section names and contents belong to the preprocess stage):
//
//   const Fingerprint fp = FingerprintBuilder()
//       .addFileRelative(scene_dir / "scene.yaml", scene_dir)
//       .addDouble("weld_tolerance", params.weld_tolerance)
//       .finish();
//   CacheWriter w(fp, kSceneCacheVersion);
//   w.beginSection("hulls");
//   w.putMesh(hull);
//   w.endSection();
//   w.commit(scene_dir / ".rsc" / "cache.bin");
//
//   const CacheReader r = CacheReader::open(path, kSceneCacheVersion, fp);  // throws CacheError
//   SectionReader s = r.section("hulls");
//   TriangleMesh hull = s.getMesh();
//   s.expectEnd();
