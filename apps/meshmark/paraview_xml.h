// SPDX-License-Identifier: GPL-3.0-or-later
// The ParaView server-manager XML of the plugin, generated from the stage
// descriptions (pipelines/stages.cpp): one proxy per stage, every property
// with its documentation, default and domain. `meshmark stages
// --paraview-xml` prints it; the plugin's build runs that.
#pragma once

#include <string>

namespace meshmark
{
std::string ParaViewServerManagerXml();
}
