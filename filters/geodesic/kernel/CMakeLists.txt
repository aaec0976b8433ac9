# SPDX-License-Identifier: GPL-3.0-or-later
# The geodesic method's kernel, plain C++ (cmake/MeshMarkKernels.cmake).
meshmark_method_kernel(geodesic)
