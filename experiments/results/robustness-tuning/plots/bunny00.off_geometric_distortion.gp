set terminal png size 800,500 font ',11'
set output '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.png'
set title 'MRMS (% of bbox diagonal) against strength: bunny00.off (geometric calibration)'
set xlabel 'strength (alpha)'
set ylabel 'MRMS (% of bbox diagonal)'
set logscale x
set grid
set key outside right
plot '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 0 with points pt 7 title 'cho-mean', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 1 with points pt 7 title 'cho-var', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 2 with points pt 7 title 'geodesic-mean', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 3 with points pt 7 title 'geodesic-var', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 4 with points pt 7 title 'normal-bins', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 5 with points pt 7 title 'geodesic-robust', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 6 with points pt 7 title 'geodesic-private', '/tmp/tmp.xRk4SaZ2xe/plots/bunny00.off_geometric_distortion.dat' index 7 with points pt 7 title 'surface-private', 0.02 with lines dt 2 lc rgb 'gray' title 'budget'
