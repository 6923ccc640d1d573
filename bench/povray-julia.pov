// POV-Ray 3.7 scene for the side-by-side benchmark in the README: the quaternion Julia set of
// mu = (-0.2, 0.8, 0, 0), 8 iterations, seen from 3 units away with a 40 degree vertical view
// (POV-Ray's angle is horizontal: 2 atan(16/9 tan 20) = 65.8 degrees at 1280x720).
// julia4d's equivalent is examples/default.yaml.
//   povray +Ibench/povray-julia.pov +W1280 +H720 +WT2 -D +A0 +O/tmp/pov.png
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera { perspective location <0, 0, -3> look_at <0, 0, 0> up y right x*image_width/image_height angle 65.8 }
light_source { <-10, 10, -10> color rgb 1 }
background { color rgb 0 }
julia_fractal {
  <-0.2, 0.8, 0, 0>
  quaternion
  sqr
  max_iteration 8
  precision 15
  slice <0, 0, 0, 1>, 0
  pigment { color rgb <0.85, 0.55, 0.3> }
  finish { ambient 0.1 diffuse 0.9 specular 0.5 }
}
