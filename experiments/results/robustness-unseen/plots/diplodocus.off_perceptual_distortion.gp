set terminal png size 800,500 font ',11'
set output '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.png'
set title 'MSDM2 against strength: diplodocus.off (perceptual calibration)'
set xlabel 'strength (alpha)'
set ylabel 'MSDM2'
set logscale x
set grid
set key outside right
plot '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 0 with points pt 7 title 'cho-mean', '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 1 with points pt 7 title 'cho-var', '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 2 with points pt 7 title 'geodesic-mean', '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 3 with points pt 7 title 'geodesic-var', '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 4 with points pt 7 title 'normal-bins', '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 5 with points pt 7 title 'geodesic-robust', '/tmp/tmp.PXoCg8rBnD/plots/diplodocus.off_perceptual_distortion.dat' index 6 with points pt 7 title 'geodesic-private', 0.2 with lines dt 2 lc rgb 'gray' title 'budget'
