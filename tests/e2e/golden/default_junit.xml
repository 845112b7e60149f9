<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="tumblerig eol_8dut" tests="120" failures="0" errors="0" time="<wall>">
  <testsuite name="dut1 mpu9250 i2c-1 0x68" tests="15" failures="0" errors="0">
    <testcase classname="dut1" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut1" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut1" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut1" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut1" name="bias_x"></testcase>
    <testcase classname="dut1" name="sensitivity_x"></testcase>
    <testcase classname="dut1" name="bias_y"></testcase>
    <testcase classname="dut1" name="sensitivity_y"></testcase>
    <testcase classname="dut1" name="bias_z"></testcase>
    <testcase classname="dut1" name="sensitivity_z"></testcase>
    <testcase classname="dut1" name="cross_axis_xy"></testcase>
    <testcase classname="dut1" name="cross_axis_xz"></testcase>
    <testcase classname="dut1" name="noise_density_x"></testcase>
    <testcase classname="dut1" name="noise_density_y"></testcase>
    <testcase classname="dut1" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut2 mpu9250 i2c-1 0x69" tests="15" failures="0" errors="0">
    <testcase classname="dut2" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut2" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut2" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut2" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut2" name="bias_x"></testcase>
    <testcase classname="dut2" name="sensitivity_x"></testcase>
    <testcase classname="dut2" name="bias_y"></testcase>
    <testcase classname="dut2" name="sensitivity_y"></testcase>
    <testcase classname="dut2" name="bias_z"></testcase>
    <testcase classname="dut2" name="sensitivity_z"></testcase>
    <testcase classname="dut2" name="cross_axis_xy"></testcase>
    <testcase classname="dut2" name="cross_axis_xz"></testcase>
    <testcase classname="dut2" name="noise_density_x"></testcase>
    <testcase classname="dut2" name="noise_density_y"></testcase>
    <testcase classname="dut2" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut3 mpu9250 i2c-2 0x68" tests="15" failures="0" errors="0">
    <testcase classname="dut3" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut3" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut3" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut3" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut3" name="bias_x"></testcase>
    <testcase classname="dut3" name="sensitivity_x"></testcase>
    <testcase classname="dut3" name="bias_y"></testcase>
    <testcase classname="dut3" name="sensitivity_y"></testcase>
    <testcase classname="dut3" name="bias_z"></testcase>
    <testcase classname="dut3" name="sensitivity_z"></testcase>
    <testcase classname="dut3" name="cross_axis_xy"></testcase>
    <testcase classname="dut3" name="cross_axis_xz"></testcase>
    <testcase classname="dut3" name="noise_density_x"></testcase>
    <testcase classname="dut3" name="noise_density_y"></testcase>
    <testcase classname="dut3" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut4 mpu9250 i2c-2 0x69" tests="15" failures="0" errors="0">
    <testcase classname="dut4" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut4" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut4" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut4" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut4" name="bias_x"></testcase>
    <testcase classname="dut4" name="sensitivity_x"></testcase>
    <testcase classname="dut4" name="bias_y"></testcase>
    <testcase classname="dut4" name="sensitivity_y"></testcase>
    <testcase classname="dut4" name="bias_z"></testcase>
    <testcase classname="dut4" name="sensitivity_z"></testcase>
    <testcase classname="dut4" name="cross_axis_xy"></testcase>
    <testcase classname="dut4" name="cross_axis_xz"></testcase>
    <testcase classname="dut4" name="noise_density_x"></testcase>
    <testcase classname="dut4" name="noise_density_y"></testcase>
    <testcase classname="dut4" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut5 lsm9ds1 i2c-1 0x6a" tests="15" failures="0" errors="0">
    <testcase classname="dut5" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut5" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut5" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut5" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut5" name="bias_x"></testcase>
    <testcase classname="dut5" name="sensitivity_x"></testcase>
    <testcase classname="dut5" name="bias_y"></testcase>
    <testcase classname="dut5" name="sensitivity_y"></testcase>
    <testcase classname="dut5" name="bias_z"></testcase>
    <testcase classname="dut5" name="sensitivity_z"></testcase>
    <testcase classname="dut5" name="cross_axis_xy"></testcase>
    <testcase classname="dut5" name="cross_axis_xz"></testcase>
    <testcase classname="dut5" name="noise_density_x"></testcase>
    <testcase classname="dut5" name="noise_density_y"></testcase>
    <testcase classname="dut5" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut6 lsm9ds1 i2c-1 0x6b" tests="15" failures="0" errors="0">
    <testcase classname="dut6" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut6" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut6" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut6" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut6" name="bias_x"></testcase>
    <testcase classname="dut6" name="sensitivity_x"></testcase>
    <testcase classname="dut6" name="bias_y"></testcase>
    <testcase classname="dut6" name="sensitivity_y"></testcase>
    <testcase classname="dut6" name="bias_z"></testcase>
    <testcase classname="dut6" name="sensitivity_z"></testcase>
    <testcase classname="dut6" name="cross_axis_xy"></testcase>
    <testcase classname="dut6" name="cross_axis_xz"></testcase>
    <testcase classname="dut6" name="noise_density_x"></testcase>
    <testcase classname="dut6" name="noise_density_y"></testcase>
    <testcase classname="dut6" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut7 lsm9ds1 i2c-2 0x6a" tests="15" failures="0" errors="0">
    <testcase classname="dut7" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut7" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut7" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut7" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut7" name="bias_x"></testcase>
    <testcase classname="dut7" name="sensitivity_x"></testcase>
    <testcase classname="dut7" name="bias_y"></testcase>
    <testcase classname="dut7" name="sensitivity_y"></testcase>
    <testcase classname="dut7" name="bias_z"></testcase>
    <testcase classname="dut7" name="sensitivity_z"></testcase>
    <testcase classname="dut7" name="cross_axis_xy"></testcase>
    <testcase classname="dut7" name="cross_axis_xz"></testcase>
    <testcase classname="dut7" name="noise_density_x"></testcase>
    <testcase classname="dut7" name="noise_density_y"></testcase>
    <testcase classname="dut7" name="noise_density_z"></testcase>
  </testsuite>
  <testsuite name="dut8 lsm9ds1 i2c-2 0x6b" tests="15" failures="0" errors="0">
    <testcase classname="dut8" name="g_norm_std[Z]"></testcase>
    <testcase classname="dut8" name="g_norm_corrected_std[Z]"></testcase>
    <testcase classname="dut8" name="g_norm_std[Y]"></testcase>
    <testcase classname="dut8" name="g_norm_corrected_std[Y]"></testcase>
    <testcase classname="dut8" name="bias_x"></testcase>
    <testcase classname="dut8" name="sensitivity_x"></testcase>
    <testcase classname="dut8" name="bias_y"></testcase>
    <testcase classname="dut8" name="sensitivity_y"></testcase>
    <testcase classname="dut8" name="bias_z"></testcase>
    <testcase classname="dut8" name="sensitivity_z"></testcase>
    <testcase classname="dut8" name="cross_axis_xy"></testcase>
    <testcase classname="dut8" name="cross_axis_xz"></testcase>
    <testcase classname="dut8" name="noise_density_x"></testcase>
    <testcase classname="dut8" name="noise_density_y"></testcase>
    <testcase classname="dut8" name="noise_density_z"></testcase>
  </testsuite>
</testsuites>
