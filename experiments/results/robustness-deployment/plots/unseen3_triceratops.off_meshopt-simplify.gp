set terminal png size 800,500 font ',11'
set output '/tmp/tmp.ZhKhv3Aeia/plots/unseen3_triceratops.off_meshopt-simplify.png'
set title 'BER against meshopt-simplify level: unseen3/triceratops.off'
set xlabel '% of the triangles kept (meshoptimizer)'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot '/tmp/tmp.ZhKhv3Aeia/plots/unseen3_triceratops.off_meshopt-simplify.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.ZhKhv3Aeia/plots/unseen3_triceratops.off_meshopt-simplify.dat' index 1 with linespoints lw 2 title 'geodesic-robust (geometric)'
