set terminal png size 800,500 font ',11'
set output 'bench/results/normal-bins-protocol/plots/armadillo.off_geometric_distortion.png'
set title 'MRMS (% of bbox diagonal) against strength: armadillo.off (geometric calibration)'
set xlabel 'strength (alpha)'
set ylabel 'MRMS (% of bbox diagonal)'
set logscale x
set grid
set key outside right
plot 'bench/results/normal-bins-protocol/plots/armadillo.off_geometric_distortion.dat' index 0 with points pt 7 title 'cho-mean', 'bench/results/normal-bins-protocol/plots/armadillo.off_geometric_distortion.dat' index 1 with points pt 7 title 'cho-var', 'bench/results/normal-bins-protocol/plots/armadillo.off_geometric_distortion.dat' index 2 with points pt 7 title 'normal-bins', 'bench/results/normal-bins-protocol/plots/armadillo.off_geometric_distortion.dat' index 3 with points pt 7 title 'normal-bins-mean', 'bench/results/normal-bins-protocol/plots/armadillo.off_geometric_distortion.dat' index 4 with points pt 7 title 'normal-bins-mean-area', 0.02 with lines dt 2 lc rgb 'gray' title 'budget'
