#pragma once
/// @file model.h
/// Convenience header: the whole rigid-body model layer (loading, data, algorithms).

#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/configuration.h"
#include "legged_nmpc/model/crba.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/rnea.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/model/spatial.h"
