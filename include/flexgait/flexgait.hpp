// flexgait: the seven-link heel-toe biped of Fu et al. 2014, its dynamics and ground contact.
#pragma once

#include "flexgait/contact/contact.hpp"
#include "flexgait/control/pd.hpp"
#include "flexgait/integrators/cvode.hpp"
#include "flexgait/integrators/fixed_step.hpp"
#include "flexgait/integrators/simulation.hpp"
#include "flexgait/model/dynamics.hpp"
#include "flexgait/model/kinematics.hpp"
#include "flexgait/model/model.hpp"
#include "flexgait/model/parameters.hpp"
#include "flexgait/model/standing.hpp"
#include "flexgait/model/state_derivative.hpp"
#include "flexgait/model/types.hpp"
#include "flexgait/version.hpp"
