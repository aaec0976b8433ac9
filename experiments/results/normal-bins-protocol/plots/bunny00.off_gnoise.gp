set terminal png size 800,500 font ',11'
set output 'bench/results/normal-bins-protocol/plots/bunny00.off_gnoise.png'
set title 'BER against gnoise level: bunny00.off'
set xlabel '% of the mean vertex-centroid distance (Gaussian sigma)'
set ylabel 'BER (mean over 5 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot 'bench/results/normal-bins-protocol/plots/bunny00.off_gnoise.dat' index 0 with linespoints lw 2 title 'cho-mean (geometric)', 'bench/results/normal-bins-protocol/plots/bunny00.off_gnoise.dat' index 1 with linespoints lw 2 title 'cho-var (geometric)', 'bench/results/normal-bins-protocol/plots/bunny00.off_gnoise.dat' index 2 with linespoints lw 2 title 'normal-bins (geometric)', 'bench/results/normal-bins-protocol/plots/bunny00.off_gnoise.dat' index 3 with linespoints lw 2 title 'normal-bins-mean (geometric)', 'bench/results/normal-bins-protocol/plots/bunny00.off_gnoise.dat' index 4 with linespoints lw 2 title 'normal-bins-mean-area (geometric)'
