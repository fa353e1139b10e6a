#include "core/error.h"
#include "scene/scene.h"
