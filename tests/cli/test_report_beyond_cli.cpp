// SPDX-License-Identifier: GPL-3.0-or-later
// Reports of the studies beyond the paper (to be written).
