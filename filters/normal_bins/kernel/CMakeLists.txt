# SPDX-License-Identifier: GPL-3.0-or-later
# The normal_bins method's kernel, plain C++ (cmake/MeshMarkKernels.cmake).
meshmark_method_kernel(normal_bins ${MESHMARK_NLOPT_TARGET})
