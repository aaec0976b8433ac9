set terminal png size 800,500 font ',11'
set output '/tmp/tmp.yxbiQMlNos/plots/heart-5ch.stl_perceptual_distortion.png'
set title 'MSDM2 against strength: heart-5ch.stl (perceptual calibration)'
set xlabel 'strength (alpha)'
set ylabel 'MSDM2'
set logscale x
set grid
set key outside right
plot '/tmp/tmp.yxbiQMlNos/plots/heart-5ch.stl_perceptual_distortion.dat' index 0 with points pt 7 title 'surface-private', 0.2 with lines dt 2 lc rgb 'gray' title 'budget'
