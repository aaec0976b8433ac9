set terminal png size 800,500 font ',11'
set output 'bench/results/normal-bins-protocol/plots/armadillo.off_cluster.png'
set title 'BER against cluster level: armadillo.off'
set xlabel 'target % of the faces removed (grid vertex clustering)'
set ylabel 'BER (mean over 5 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot 'bench/results/normal-bins-protocol/plots/armadillo.off_cluster.dat' index 0 with linespoints lw 2 title 'cho-mean (geometric)', 'bench/results/normal-bins-protocol/plots/armadillo.off_cluster.dat' index 1 with linespoints lw 2 title 'cho-var (geometric)', 'bench/results/normal-bins-protocol/plots/armadillo.off_cluster.dat' index 2 with linespoints lw 2 title 'normal-bins (geometric)', 'bench/results/normal-bins-protocol/plots/armadillo.off_cluster.dat' index 3 with linespoints lw 2 title 'normal-bins-mean (geometric)', 'bench/results/normal-bins-protocol/plots/armadillo.off_cluster.dat' index 4 with linespoints lw 2 title 'normal-bins-mean-area (geometric)'
