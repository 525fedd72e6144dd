#include "wos/pipeline/walk_log.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "wos/core/output_file.hpp"

namespace wos::pipeline {

std::string logCsvHeader() {
  return "t,com_ref_x,com_ref_y,com_ref_z,com_x,com_y,com_z,zmp_x,zmp_y,zmp_z,swing_ref_x,"
         "swing_ref_y,swing_ref_z,left_x,left_y,left_z,right_x,right_y,right_z,base_z,"
         "friction_ratio,foot_friction_ratio,left_fz,right_fz,single_support,qp_iterations,qp_"
         "solve_time_s,"
         "left_tilt,right_tilt,left_cop_x,left_cop_y,right_cop_x,right_cop_y,left_ankle_roll_"
         "offset,"
         "left_ankle_pitch_offset,right_ankle_roll_offset,right_ankle_pitch_offset,torque_"
         "saturations,gait_friction_ratio,riser_force,max_torque_ratio,max_speed_ratio,com_true_x,"
         "com_true_y,com_true_z,zmp_measured_x,zmp_measured_y,zmp_measured_z,box_x,box_y,box_z,"
         "box_yaw,left_force_x,left_force_y,left_force_z,right_force_x,right_force_y,"
         "right_force_z";
}

void writeLogCsv(const std::string& path, const std::vector<WalkLogRow>& log) {
  OutputFile file(path, "log");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(file.temporaryPath().c_str(), "w"),
                                                    &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + path);
  fmt::print(f.get(), "{}\n", logCsvHeader());
  const auto v = [](const Vec3& p) {
    return fmt::format("{:.5f},{:.5f},{:.5f}", p.x(), p.y(), p.z());
  };
  for (const WalkLogRow& r : log) {
    fmt::print(f.get(),
               "{:.3f},{},{},{},{},{},{},{:.5f},{:.4f},{:.4f},{:.2f},{:.2f},{},{},{:.3e},{:.4f},{:."
               "4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.4f},{:.1f},{:.3f}"
               ",{:.3f},{},{},{},{:.5f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f}\n",
               r.t, v(r.comRef), v(r.com), v(r.zmpRef), v(r.swingRef), v(r.leftFoot),
               v(r.rightFoot), r.baseHeight, r.frictionRatio, r.footFrictionRatio, r.leftForce,
               r.rightForce, r.singleSupport, r.qpIterations, r.qpSolveTime, r.soleTilt[0],
               r.soleTilt[1], r.cop[0].x(), r.cop[0].y(), r.cop[1].x(), r.cop[1].y(),
               r.ankleOffset[0].x(), r.ankleOffset[0].y(), r.ankleOffset[1].x(),
               r.ankleOffset[1].y(), r.torqueSaturations, r.gaitFrictionRatio, r.riserForce,
               r.maxTorqueRatio, r.maxSpeedRatio, v(r.comTrue), v(r.zmpMeasured), v(r.box.center),
               r.box.yaw, r.footForce[0].x(), r.footForce[0].y(), r.footForce[0].z(),
               r.footForce[1].x(), r.footForce[1].y(), r.footForce[1].z());
  }
  const bool written = std::ferror(f.get()) == 0;
  if (std::fclose(f.release()) != 0 || !written) throw std::runtime_error("cannot write " + path);
  file.commit();
}

}  // namespace wos::pipeline
