#pragma once
// Everything of rsc::cache: the container format, fingerprints, writer, reader.
#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_reader.h"
#include "rsc/cache/cache_writer.h"
#include "rsc/cache/fingerprint.h"
#include "rsc/cache/format.h"
