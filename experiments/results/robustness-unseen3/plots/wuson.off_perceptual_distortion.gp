set terminal png size 800,500 font ',11'
set output '/tmp/tmp.Vk24K3FerV/plots/wuson.off_perceptual_distortion.png'
set title 'MSDM2 against strength: wuson.off (perceptual calibration)'
set xlabel 'strength (alpha)'
set ylabel 'MSDM2'
set logscale x
set grid
set key outside right
plot '/tmp/tmp.Vk24K3FerV/plots/wuson.off_perceptual_distortion.dat' index 2 with points pt 7 title 'geodesic-mean', '/tmp/tmp.Vk24K3FerV/plots/wuson.off_perceptual_distortion.dat' index 3 with points pt 7 title 'geodesic-var', '/tmp/tmp.Vk24K3FerV/plots/wuson.off_perceptual_distortion.dat' index 5 with points pt 7 title 'geodesic-robust', 0.2 with lines dt 2 lc rgb 'gray' title 'budget'
